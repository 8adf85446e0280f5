"""Self-discovery with parameterised actions: trials that record positions and parameters.

Each trial is today's (a fresh seeded scene with one object of a kind in a start state,
the background taken, the action, the camera's look) with the action's parameters drawn
from its declared ranges and the positions seen: ``start_xy`` before and ``end_xy`` after
(null when the camera sees no object), and the robot's ground truth beside them when it
has the hook (``true_start_xy``, ``true_end_xy``). The parameters of trial t of a cell
(kind, start state, action) are point t of a scrambled Sobol sequence seeded by the cell
(scipy.stats.qmc): space-filling, and the same whatever was run before, so a run resumes
where it stopped (trials already in the log are kept, not redone).
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy.stats import qmc

from likeme.base.seeds import trial_seed
from likeme.continuous.trials import parameterised
from likeme.core.learning.experience import TRIAL_SEED_TAG
from likeme.loops.explore.log import LogWriter, trial_key
from likeme.loops.explore.setting import check_header, log_header
from likeme.loops.trial import OBJECT, TrialSpec, start_scene, trial_record
from likeme.perception import Background, detect
from likeme.robot import ParameterisedRobot, Robot, true_position

__all__ = ["draw_params", "run_param_trial", "explore_continuous", "ContinuousRun",
           "PARAMS_TAG"]

#: The tag of the parameter sequence's seed: ``trial_seed(seed, PARAMS_TAG, kind, state,
#: action)``.
PARAMS_TAG = "params"


@dataclass(frozen=True)
class ContinuousRun:
    """log: the file; ran / kept: trials run now / already in the log."""

    log: Path
    ran: int
    kept: int


def draw_params(ranges: dict[str, tuple[float, float]], *, seed: int, index: int
                ) -> dict[str, float]:
    """Point ``index`` of the scrambled Sobol sequence seeded ``seed``, in ``ranges``."""
    sobol = qmc.Sobol(d=len(ranges), scramble=True, seed=np.random.default_rng(seed))
    if index:
        sobol.fast_forward(index)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")   # "not a power of 2": one point at a time is fine
        u = sobol.random(1)[0]
    return {p: round(float(lo + x * (hi - lo)), 6) for x, (p, (lo, hi)) in
            zip(u, ranges.items(), strict=True)}


def _look(robot: Robot, background: Background) -> tuple[str | None, list[float] | None]:
    """(state, [x, y]) of the largest object the camera sees, (None, None) for none."""
    found = detect(robot.observe(), camera=robot.camera, background=background,
                   domain=robot.domain)
    if not found:
        return None, None
    best = max(found, key=lambda d: d.area_px)
    return best.state, [round(float(c), 5) for c in best.centroid]


def run_param_trial(robot: ParameterisedRobot, spec: TrialSpec, *, seed: int,
                    params: dict[str, float]) -> dict[str, Any]:
    """One parameterised trial from a fresh seeded scene; its log record."""
    start = time.perf_counter()
    background = start_scene(robot, spec.kind, spec.state, seed=seed)
    _, start_xy = _look(robot, background)
    true_start = true_position(robot, OBJECT)
    outcome = robot.act_with(OBJECT, spec.action, params)
    state, end_xy = _look(robot, background)
    outside = robot.domain.outside_state
    record = trial_record(spec, seed, state if state is not None else outside, outcome,
                          start)
    record.update({"params": params, "start_xy": start_xy, "end_xy": end_xy})
    true_end = true_position(robot, OBJECT)
    if true_start is not None and true_end is not None:
        record["true_start_xy"] = [round(float(c), 5) for c in true_start]
        record["true_end_xy"] = [round(float(c), 5) for c in true_end]
    return record


def explore_continuous(robot: ParameterisedRobot, *, log: str | Path, trials: int, seed: int = 0,
                       kinds: Sequence[str] | None = None,
                       states: Sequence[str] | None = None,
                       actions: Sequence[str] | None = None) -> ContinuousRun:
    """``trials`` trials of every (kind, start state, parameterised action) of
    ``robot.domain`` on ``robot`` (a ParameterisedRobot), appended to ``log``;
    ``states``, ``actions``: only these start states and parameterised actions."""
    spec = robot.domain
    dom = spec.domain
    todo = {a: s for a, s in parameterised(spec).items() if actions is None or a in actions}
    with LogWriter(log, header=log_header(spec, seed=seed)) as writer:
        check_header(writer.path, writer.contents.header, spec, seed)
        done = {trial_key(r) for r in writer.contents.records}
        ran = 0
        for kind in kinds or dom.kinds:
            for state in states or dom.start_states:
                for action, a in todo.items():
                    cell = trial_seed(seed, PARAMS_TAG, kind, state, action)
                    for t in range(trials):
                        ts = TrialSpec(kind, state, action, t)
                        if (kind, state, action, t) in done:
                            continue
                        params = draw_params(dict(a.ranges), seed=cell, index=t)
                        writer.write(run_param_trial(
                            robot, ts, seed=trial_seed(seed, TRIAL_SEED_TAG, *ts),
                            params=params))
                        ran += 1
    return ContinuousRun(Path(log), ran, len(done))
