"""The trials check_robot runs, and what it tallies of them.

Every kind x start state x action, ``seeds`` seeds each: a fresh scene (reset), what
the camera sees of it, the action, what the camera sees after; beside each reading the
robot's ground truth (the hook ``state(name)`` where offered, else what the robot said:
the state it was reset to, the Outcome's final state). The tallies say, per kind and
state, how often the camera agreed; what the hook said against the robot's own reports;
whether the same seed gave the same frames and outcomes; and what colour the camera saw
each kind as (against the kind's ``rgba``, for frames sent as BGR).
"""

from __future__ import annotations

from collections import Counter, defaultdict
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from likeme.perception import Background, Frame, detect
from likeme.robot.protocol import Robot, true_state

__all__ = ["Sweep", "run_sweep", "read_state", "OBJECT", "NOTHING", "OBJECT_MM"]

#: The name check_robot gives the one object it puts on the table.
OBJECT = "object"
#: What the camera saw when perception found no object at all.
NOTHING = None
#: [mm] a pixel this much nearer the camera than the empty table belongs to an object
#: (perception's own background tolerance: 15 mm).
OBJECT_MM = 15


@dataclass
class Sweep:
    """What the trials showed (see the module). ``readings[(kind, truth)]``: Counter of
    the states the camera saw (NOTHING: no object); ``lies``: (what the robot reported,
    what state() said, the trial) where they differ; ``unseeded``: the first trial whose
    repeat under the same seed differed; ``colors[kind]``: mean RGB of its pixels."""

    trials: int = 0
    readings: dict[tuple[str, str], Counter] = field(default_factory=lambda: defaultdict(Counter))
    examples: dict[tuple[str, str, Any], str] = field(default_factory=dict)
    lies: list[tuple[str, str, str]] = field(default_factory=list)
    hook_checks: int = 0
    unseeded: str | None = None
    colors: dict[str, list[np.ndarray]] = field(default_factory=lambda: defaultdict(list))


def read_state(robot: Robot, frame: Frame, background: Background) -> str | None:
    """The state of the largest object perception sees in ``frame``; NOTHING for none."""
    return _read(robot, frame, background)


def _read(robot: Robot, frame: Frame, background: Background) -> str | None:
    seen = detect(frame, camera=robot.camera, background=background, domain=robot.domain)
    return max(seen, key=lambda d: d.area_px).state if seen else NOTHING


def _color(frame: Frame, empty: Frame) -> np.ndarray | None:
    """Mean RGB of the pixels nearer than the empty table by OBJECT_MM (None: none)."""
    near = (frame.depth > 0) & (empty.depth > 0) & (
        empty.depth.astype(np.int32) - frame.depth.astype(np.int32) > OBJECT_MM)
    return frame.color[near].mean(axis=0) if near.any() else None


def _same(a: Sequence[Frame], b: Sequence[Frame]) -> bool:
    return all(np.array_equal(x.color, y.color) and np.array_equal(x.depth, y.depth)
               for x, y in zip(a, b, strict=True))


class _Trials:
    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.sweep = Sweep()
        self.first: dict[tuple[str, str, int], tuple[Frame, Frame]] = {}

    def reading(self, kind: str, truth: str, seen: str | None, trial: str) -> None:
        self.sweep.readings[(kind, truth)][seen] += 1
        self.sweep.examples.setdefault((kind, truth, seen), trial)

    def hook(self, reported: str, trial: str) -> str:
        """The ground truth: state() where offered (tallied against ``reported``)."""
        truth = true_state(self.robot, OBJECT)
        if truth is None:
            return reported
        self.sweep.hook_checks += 1
        if truth != reported:
            self.sweep.lies.append((reported, truth, trial))
        return truth

    def scene(self, kind: str, start: str, seed: int) -> tuple[Background, Frame]:
        robot = self.robot
        robot.reset({OBJECT: (kind, start)}, seed=seed)
        empty, frame = robot.observe_background(), robot.observe()
        key = (kind, start, seed)
        if key not in self.first:
            self.first[key] = (empty, frame)
            trial = f"reset of a {kind} to {start} with seed {seed}"
            self.reading(kind, self.hook(start, trial), _read(robot, frame, _bg(empty)), trial)
            color = _color(frame, empty)
            if color is not None:
                self.sweep.colors[kind].append(color)
        elif self.sweep.unseeded is None and not _same(self.first[key], (empty, frame)):
            self.sweep.unseeded = f"reset({{{OBJECT!r}: ({kind!r}, {start!r})}}, seed={seed})"
        return _bg(empty), frame

    def trial(self, kind: str, start: str, action: str, seed: int) -> tuple[str, Frame]:
        background, _ = self.scene(kind, start, seed)
        outcome = self.robot.act(OBJECT, action)
        after = self.robot.observe()
        name = f"{action} on a {kind} in {start} with seed {seed}"
        truth = self.hook(outcome.final_state, f"after {name}")
        self.reading(kind, truth, _read(self.robot, after, background), f"after {name}")
        self.sweep.trials += 1
        return outcome.final_state, after


def _bg(frame: Frame) -> Background:
    return Background.from_frames([frame])


def run_sweep(robot: Robot, *, kinds: Sequence[str], starts: Sequence[str],
              actions: Sequence[str], seeds: Sequence[int]) -> Sweep:
    """Run every kind x start x action x seed trial on ``robot`` (a CheckedRobot), then
    repeat the first kind's and start's trials under the first seed (determinism)."""
    run = _Trials(robot)
    firsts: list[tuple[str, Frame]] = []
    for kind in kinds:
        for start in starts:
            for seed in seeds:
                for action in actions:
                    done = run.trial(kind, start, action, seed)
                    if (kind, start, seed) == (kinds[0], starts[0], seeds[0]):
                        firsts.append(done)
    for action, (state, frame) in zip(actions, firsts, strict=True):
        again, frame2 = run.trial(kinds[0], starts[0], action, seeds[0])
        if run.sweep.unseeded is None and (again != state or not _same([frame], [frame2])):
            run.sweep.unseeded = (f"act({OBJECT!r}, {action!r}) after reset of a {kinds[0]} "
                                  f"to {starts[0]} with seed={seeds[0]}")
    return run.sweep
