"""Exploration with distractors: other objects on the table while the robot tries one.

``likeme explore --distractors K`` lays out, beside the object tried (``OBJECT``), K
other objects (``distractor1`` ... ``distractorK``) of the domain's kinds in its start
states, drawn from the trial's seed (so the same trial has the same distractors whatever
the order, the workers or a resume); the robot's ``reset`` keeps objects apart, so they
start away from the object tried. The final state of the object tried is read through
the camera by :class:`likeme.loops.table_view.TableView`, which tells it from the distractors
(the distractors were not acted on and should be where they were). The record lists the
distractors (``"distractors": [[kind, state], ...]``); learning reads only the object
tried, so it is unchanged.

With ``appearance``, the frame before the action also yields appearance samples of the
objects the robot knows (``likeme.loops.explore.appearance_trials.labelled_features``) in the
record's ``"appearance"`` key, for ``likeme fit-appearance --log``.
"""

from __future__ import annotations

import time
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from likeme.base.errors import DataError
from likeme.base.seeds import trial_seed
from likeme.loops.trial import OBJECT, TrialSpec, perceive_state, run_trial, trial_record
from likeme.robot import Robot

__all__ = ["distractors", "run_crowded_trial", "crowded_task", "check_distractors",
           "MAX_DISTRACTORS", "DISTRACTOR_TAG"]

#: At most this many distractors: each needs its own spot on the table, apart from the
#: others (the paper's table holds about a dozen pear-sized objects).
MAX_DISTRACTORS = 8
#: The tag of the distractors' seed, ``trial_seed(trial seed, DISTRACTOR_TAG)``.
DISTRACTOR_TAG = "distractors"


def distractors(spec: Any, *, count: int, seed: int,
                away_from: str | None = None) -> dict[str, tuple[str, str]]:
    """``count`` distractors name -> (kind, start state), drawn from ``seed``, in the
    start states other than ``away_from`` (the object tried's) when there are others."""
    _check_count(count)
    dom = spec.domain
    starts = [s for s in dom.start_states or dom.states if s != away_from] or (
        dom.start_states or dom.states)
    rng = np.random.default_rng(trial_seed(seed, DISTRACTOR_TAG))
    return {f"distractor{i + 1}": (str(rng.choice(dom.kinds)), str(rng.choice(starts)))
            for i in range(count)}


def _check_count(count: object) -> None:
    if isinstance(count, bool) or not isinstance(count, int) or not 0 <= count <= MAX_DISTRACTORS:
        raise DataError(f"--distractors must be an integer in 0..{MAX_DISTRACTORS}, got "
                        f"{count!r}")


def run_crowded_trial(robot: Robot, spec: TrialSpec, seed: int, *, distractors_: int = 0,
                      appearance: bool = False) -> dict[str, Any]:
    """One trial (as ``run_trial``) with ``distractors_`` other objects on the table and,
    with ``appearance``, the appearance samples of its first frame."""
    # imported here: an exploration without distractors or appearance (its workers too)
    # then starts without scipy.optimize and the appearance model
    from likeme.loops.explore.appearance_trials import RECORD_KEY, labelled_features
    from likeme.loops.table_view import TableView

    start = time.perf_counter()
    placed = {OBJECT: (spec.kind, spec.state),
              **distractors(robot.domain, count=distractors_, seed=seed, away_from=spec.state)}
    robot.reset(placed, seed=seed)
    extra: dict[str, Any] = {}
    if distractors_:
        extra["distractors"] = [list(v) for n, v in placed.items() if n != OBJECT]
    view = TableView(robot, kinds={n: k for n, (k, _) in placed.items()})
    first = robot.observe()
    if appearance:
        got = labelled_features(first, camera=robot.camera, background=view.background,
                                domain=robot.domain, placed=placed)
        extra[RECORD_KEY] = [{"kind": k, "features": [round(float(v), 6) for v in x]}
                             for k, x in got]
    if distractors_:
        view.look(hints={n: s for n, (_, s) in placed.items()}, frame=first)
    outcome = robot.act(OBJECT, spec.action)
    if distractors_:
        perceived = _state(view.look(moved={OBJECT}).objects[OBJECT].state, robot)
    else:
        perceived = perceive_state(robot, view.background)
    return trial_record(spec, seed, perceived, outcome, start) | extra


def _state(state: str | None, robot: Robot) -> str:
    if state is None:
        raise DataError("the camera does not see the object tried, and the domain has no "
                        f"state outside the table to put it in ({robot.domain.source})")
    return state


def crowded_task(*, distractors: int = 0, appearance: bool = False) -> Any:
    """The trial function of an exploration: ``run_trial`` itself when there is nothing
    to add (the log is then exactly an ordinary one), else ``run_crowded_trial`` with
    the options bound (picklable, for worker processes and Ray actors)."""
    _check_count(distractors)
    if not distractors and not appearance:
        return run_trial
    return partial(run_crowded_trial, distractors_=distractors, appearance=appearance)


def check_distractors(log: Path, header: dict[str, Any] | None, count: int) -> None:
    """DataError when resuming ``log`` with another number of distractors than it was
    explored with (its header's ``distractors``, 0 when absent)."""
    if header is None:
        return
    was = header.get("distractors", 0)
    if was != count:
        raise DataError(f"{log}:1: explored with --distractors {was!r}, not {count}; rerun "
                        f"with --distractors {was!r} or give a new --log")
