"""Exploring for the teacher over a sequence of demonstrations: after each demonstration
watched, the robot updates its belief over what the person asks for
(likeme.core.uncertainty.teacher) and spends a few directed trials where that belief says
the person's next decisions lie, before it decides on this one.

The demonstrations watched so far are a JSON Lines file (``{"kind", "initial", "final"}``
a line, likeme.loops.explore.demonstrations); each step appends the one just watched.
The trials of the ``n``-th demonstration are their own plan in the exploration log
(``teacher N``), chosen by the directed planner over every row (self-discovery) with each
decision weighted by the belief after ``n`` demonstrations, so a run of ``likeme imitate
LOG --budget B --teacher DEMOS.jsonl`` per demonstration is the policy: watch, update
the belief, explore ``B`` trials for it, decide, act. The file is the record of what was
watched: a step run again appends its demonstration again.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from likeme.base.errors import DataError
from likeme.core.domain import Domain
from likeme.core.uncertainty.teacher import allowed_cells, demonstration_counts, teacher_weights
from likeme.loops.explore import ExploreSettings
from likeme.loops.explore.demonstrations import read_demonstrations
from likeme.loops.explore.directed import DirectedResult, explore_directed
from likeme.loops.explore.settings import DEFAULT_BELIEF, DirectedSettings
from likeme.robot import Robot

__all__ = ["TEACHER_PLAN", "TeacherStep", "teacher_plan", "watched", "teacher_step"]

#: The plan tag of the trials spent after a demonstration: ``teacher N``.
TEACHER_PLAN = "teacher"
#: Cells the step's summary lists: the teacher's most likely next requests.
TOP_CELLS = 3


def teacher_plan(n: int) -> str:
    """The plan tag of the trials spent after the ``n``-th demonstration (1-based)."""
    return f"{TEACHER_PLAN} {n}"


@dataclass(frozen=True)
class TeacherStep:
    """One step of the policy: ``demonstrations`` watched so far (this one included),
    ``weights`` ``(K, S, G)`` the belief the trials were chosen with, ``likely`` its
    TOP_CELLS most likely ``(kind, initial, goal, probability)``, ``result`` the directed
    exploration (None when ``budget`` was 0)."""

    demonstrations: int
    weights: np.ndarray
    likely: tuple[tuple[str, str, str, float], ...]
    result: DirectedResult | None

    @property
    def ran(self) -> int:
        return 0 if self.result is None else self.result.ran

    def lines(self) -> list[str]:
        """The step told in two lines."""
        cells = ", ".join(f"{k} {i} -> {g} {p:.2f}" for k, i, g, p in self.likely)
        out = [f"teacher: {self.demonstrations} demonstration"
               f"{'s' if self.demonstrations != 1 else ''} watched; most likely next: {cells}"]
        if self.result is not None:
            tried = len({(r["kind"], r["state"], r["action"]) for r in self.result.records})
            out.append(f"the robot spends {len(self.result.records)} trials for them "
                       f"({self.result.ran} now, {tried} rows, plan {self.result.plan!r} of "
                       f"{self.result.log})")
        return out


def watched(path: str | Path, domain: Domain) -> list[tuple[str, str, str]]:
    """The demonstrations in ``path`` (none when it does not exist yet)."""
    return read_demonstrations(path, domain) if Path(path).exists() else []


def _append(path: Path, demo: tuple[str, str, str]) -> None:
    kind, initial, final = demo
    line = json.dumps({"kind": kind, "initial": initial, "final": final})
    try:
        with path.open("a", encoding="utf-8") as f:
            f.write(line + "\n")
    except OSError as exc:
        raise DataError(f"{path}: cannot append the demonstration ({exc.strerror})") from None


def _likely(domain: Domain, weights: np.ndarray) -> tuple[tuple[str, str, str, float], ...]:
    flat = np.argsort(-weights, axis=None, kind="stable")[:TOP_CELLS]
    goals = list(domain.goals)
    out = []
    for k, s, g in zip(*np.unravel_index(flat, weights.shape), strict=True):
        out.append((domain.kinds[k], domain.states[s], goals[g], float(weights[k, s, g])))
    return tuple(out)


def teacher_step(robot: Callable[[], Robot], *, log: str | Path, demonstrations: str | Path,
                 demo: tuple[str, str, str], budget: int, domain: Domain, seed: int = 0,
                 prior: float | str = DEFAULT_BELIEF, tau: float = 0.5) -> TeacherStep:
    """Append ``demo`` ``(kind, initial, final)`` to the ``demonstrations`` file, update the
    teacher's belief and spend ``budget`` directed trials (0: none) weighted by it on
    ``log`` (likeme.loops.explore.directed, plan ``teacher N``). ``domain``: the names the
    demonstrations use (the robot's)."""
    path = Path(demonstrations)
    demos = watched(path, domain) + [demo]
    counts = demonstration_counts(domain, demos)  # checks demo's names first
    weights = teacher_weights(counts, allowed_cells(domain))
    _append(path, demo)
    result = None
    if budget:
        result = explore_directed(
            robot, settings=ExploreSettings(log=Path(log), seed=seed),
            directed=DirectedSettings(budget=budget, belief=prior, tau=tau, teacher=weights,
                                      plan=teacher_plan(len(demos))))
    return TeacherStep(demonstrations=len(demos), weights=weights,
                       likely=_likely(domain, weights), result=result)
