"""The tidy-up experiment over many cases: the numbers, a table and a figure.

``tidy_experiment`` runs every approach on the same seeded cases; ``TidySummary`` holds,
per approach, completion (every object ends where the hidden rule wants it), help
requests and the robot's own actions per case, and for likeme's rule inference its
accuracy by the number of moves demonstrated and its predicted completion (the plan's
``p_complete`` at the start) against the executed rate.
"""

from __future__ import annotations

import html
import io
import json
import math
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from likeme.base.files import write_atomic
from likeme.core import Costs, Model
from likeme.core.tidying.rules import RuleSet
from likeme.experiments.calibration_noise import CELL_SDS
from likeme.experiments.figures import new_figure
from likeme.experiments.tidy import TIDY_APPROACHES, TidyRun, run_case, tidy_cases
from likeme.loops.explore.appearance_trials import fit_appearance
from likeme.perception.appearance import AppearanceModel
from likeme.robot import Robot

__all__ = ["TidySummary", "tidy_experiment", "write_tidy"]

#: Frames per kind and start state for the appearance model fitted before the cases: a
#: diagonal Gaussian over six features is well placed by a handful.
APPEARANCE_TRIALS = 5

_LABELS = {"rules": "rules (likeme)", "repeat": "repeat the moves",
           "goals": "per-object goals"}


@dataclass(frozen=True)
class TidySummary:
    """``runs`` every run; ``completion``/``helps``/``actions``: approach -> mean per case;
    ``rule_accuracy``: moves demonstrated -> (correct MAP rules, cases); ``unambiguous``:
    (correct, cases) over the cases of two or more moves that one rule alone explains;
    ``predicted``: mean predicted completion of the rules approach, ``executed`` its rate,
    ``se`` the standard error of the executed rate (binomial at the predicted rate);
    ``sources``: the loop's steps by where their states came from (camera, reported,
    person) over every approach, ``disagreements``: steps whose state seen differed from
    the ground truth."""

    runs: tuple[TidyRun, ...]
    completion: dict[str, float]
    helps: dict[str, float]
    actions: dict[str, float]
    rule_accuracy: dict[int, tuple[int, int]]
    unambiguous: tuple[int, int]
    predicted: float
    executed: float
    se: float
    sources: dict[str, int] = field(default_factory=dict)
    disagreements: int = 0

    @property
    def within_noise(self) -> bool:
        """Whether the executed completion is within two standard errors of the predicted
        one (the issue's "within sampling noise")."""
        return bool(abs(self.executed - self.predicted) <= CELL_SDS * self.se)

    def to_dict(self) -> dict[str, Any]:
        return {"cases": len({r.case.seed for r in self.runs}), "completion": self.completion,
                "helps": self.helps, "actions": self.actions,
                "rule_accuracy": {str(m): {"correct": c, "cases": n}
                                  for m, (c, n) in self.rule_accuracy.items()},
                "unambiguous": {"correct": self.unambiguous[0], "cases": self.unambiguous[1]},
                "predicted": self.predicted, "executed": self.executed, "se": self.se,
                "sources": self.sources, "disagreements": self.disagreements,
                "within_noise": self.within_noise}


def _mean(xs: Sequence[float]) -> float:
    return sum(xs) / len(xs) if xs else math.nan


def summarise(runs: Sequence[TidyRun]) -> TidySummary:
    by = {a: [r for r in runs if r.approach == a] for a in TIDY_APPROACHES}
    acc: dict[int, tuple[int, int]] = {}
    for r in by["rules"]:
        m = len(r.case.demonstrated)
        c, n = acc.get(m, (0, 0))
        acc[m] = (c + bool(r.rule_correct), n + 1)
    clear = [r for r in by["rules"] if len(r.case.demonstrated) >= 2 and r.explaining == 1]
    pred = _mean([r.predicted for r in by["rules"] if r.predicted is not None])
    n = len(by["rules"])
    return TidySummary(
        runs=tuple(runs),
        completion={a: _mean([float(r.complete) for r in rs]) for a, rs in by.items()},
        helps={a: _mean([r.helps for r in rs]) for a, rs in by.items()},
        actions={a: _mean([r.actions for r in rs]) for a, rs in by.items()},
        rule_accuracy=dict(sorted(acc.items())),
        unambiguous=(sum(bool(r.rule_correct) for r in clear), len(clear)), predicted=pred,
        executed=_mean([float(r.complete) for r in by["rules"]]),
        se=math.sqrt(pred * (1 - pred) / n) if n and not math.isnan(pred) else math.nan,
        sources=dict(sum((Counter(r.sources) for r in runs), Counter())),
        disagreements=sum(r.disagreements for r in runs))


def tidy_experiment(model: Model, robot: Callable[[], Robot], rules: RuleSet, *, cases: int,
                    seed: int = 0, costs: Costs | None = None,
                    appearance: AppearanceModel | None = None,
                    appearance_trials: int = APPEARANCE_TRIALS,
                    progress: Callable[[int, int], None] | None = None) -> TidySummary:
    """Every approach on ``cases`` seeded cases, on one robot built from ``robot``.
    ``appearance``: the kinds' looks; None: fitted first from the robot's own frames
    (``appearance_trials`` per kind and start state; 0: the robot is told the kinds)."""
    bot = robot()
    if appearance is None and appearance_trials > 0:
        appearance = fit_appearance(bot, trials=appearance_trials, seed=seed)
    runs = []
    todo = tidy_cases(rules, n_cases=cases, seed=seed)
    for j, case in enumerate(todo):
        for approach in TIDY_APPROACHES:
            runs.append(run_case(model, bot, rules, case, approach=approach, costs=costs,
                                 appearance=appearance))
        if progress is not None:
            progress(j + 1, len(todo))
    return summarise(runs)


def _figure(s: TidySummary, path: Path) -> Path:
    fig = new_figure(figsize=(9, 3.2))
    ax1, ax2 = fig.subplots(1, 2)
    names = list(TIDY_APPROACHES)
    ax1.bar([_LABELS[a] for a in names], [s.completion[a] for a in names],
            color=["#2ca02c", "#7f7f7f", "#1f77b4"])
    ax1.axhline(s.predicted, color="k", ls="--", lw=1, label="likeme predicted")
    if not math.isnan(s.se):
        ax1.axhspan(s.predicted - 2 * s.se, s.predicted + 2 * s.se, color="k", alpha=0.1,
                    label="± 2 standard errors")
    ax1.set_ylim(0, 1)
    ax1.set_ylabel("tables completed")
    ax1.legend(loc="upper right", fontsize=8)
    ax1.tick_params(axis="x", labelsize=8)
    moves = list(s.rule_accuracy)
    ax2.bar([str(m) for m in moves], [c / n for c, n in s.rule_accuracy.values()],
            color="#2ca02c")
    for x, (c, n) in enumerate(s.rule_accuracy.values()):
        ax2.text(x, min(c / n, 0.92) + 0.03, f"{c}/{n}", ha="center", fontsize=8)
    ax2.set_ylim(0, 1)
    ax2.set_xlabel("moves demonstrated")
    ax2.set_ylabel("MAP rule = hidden rule")
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90)
    return write_atomic(path, buf.getvalue())


def tidy_html(s: TidySummary) -> str:
    """The report's tidy-up section (the figure expected beside it as tidy.png)."""
    rows = "".join(f"<tr><td>{html.escape(_LABELS[a])}</td><td>{s.completion[a]:.2f}</td>"
                   f"<td>{s.helps[a]:.2f}</td><td>{s.actions[a]:.2f}</td></tr>"
                   for a in TIDY_APPROACHES)
    acc = "".join(f"<tr><td>{m}</td><td>{c}/{n}</td><td>{c / n:.2f}</td></tr>"
                  for m, (c, n) in s.rule_accuracy.items())
    cases = len({r.case.seed for r in s.runs})
    sources = ", ".join(f"{k} {v}" for k, v in sorted(s.sources.items())) or "none"
    return ("<h2>Tidying a table</h2><p class=note>Seeded scenes of 3-5 objects; a hidden "
            "rule; the person moves 1 to n-1 of the n objects out of place, in one "
            "recording the robot watches; the robot must finish, looking again after each "
            f"action. {cases} cases.</p><img src=tidy.png><table><tr><th>approach</th>"
            "<th>completed</th><th>help requests / case</th><th>own actions / case</th>"
            f"</tr>{rows}</table><table><tr><th>moves demonstrated</th><th>MAP rule = "
            f"hidden rule</th><th>accuracy</th></tr>{acc}</table><p>On the cases of two or "
            f"more moves that one rule alone explains: {s.unambiguous[0]}/"
            f"{s.unambiguous[1]}. Completion predicted by the plan {s.predicted:.2f}, "
            f"executed {s.executed:.2f} (± {s.se:.2f} one standard error; within two: "
            f"{'yes' if s.within_noise else 'no'}). The loop's states came from {sources} "
            f"steps; the camera disagreed with the ground truth on {s.disagreements}.</p>")


def write_tidy(out: str | Path, s: TidySummary) -> dict[str, Path]:
    """``tidy.json`` and ``tidy.png`` in ``out``."""
    out = Path(out)
    return {"tidy.json": write_atomic(out / "tidy.json", json.dumps(s.to_dict(), indent=1)),
            "tidy.png": _figure(s, out / "tidy.png")}
