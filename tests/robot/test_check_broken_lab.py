"""check_robot names each way a lab's robot can be broken: every broken robot here is
the lab robot (examples/lab_robot) with one thing wrong, and the message must say which."""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest

from examples.lab_robot import LabRobot
from likeme.robot import Outcome
from likeme.testing import ConformanceError, check_robot

#: Two actions per check keep each broken robot's run to 16 trials: a carry and a shove.
ACTIONS = ["put_far_right", "slide_far_left"]


class NeverRendersBox(LabRobot):
    def _at(self, kind, xy, lift):
        return [] if kind == "box" else super()._at(kind, xy, lift)


class MirroredFar(LabRobot):
    """Puts an object told to be far_left in far_right and the other way round."""

    def _point(self, state):
        swap = {"far_left": "far_right", "far_right": "far_left"}
        return super()._point(swap.get(state, state))


class LyingState(LabRobot):
    """state() keeps saying where the object was put at reset."""

    def reset(self, objects, *, seed=None):
        super().reset(objects, seed=seed)
        self._said = {n: s for n, (_, s) in objects.items()}

    def state(self, name):
        return self._said[name]


class OutOfDomain(LabRobot):
    def act(self, name, action):
        return dataclasses.replace(super().act(name, action), final_state=float("nan"))


class RaisingAction(LabRobot):
    def act(self, name, action):
        if action == "slide_far_left":
            raise RuntimeError("gripper fault 17")
        return super().act(name, action)


class FloatDepth(LabRobot):
    def observe(self):
        frame = super().observe()
        return dataclasses.replace(frame, depth=frame.depth.astype(np.float32))


class BGRFrames(LabRobot):
    def _render(self, prisms):
        frame = super()._render(prisms)
        return dataclasses.replace(frame, color=np.ascontiguousarray(frame.color[..., ::-1]))


class Unseeded(LabRobot):
    def reset(self, objects, *, seed=None):
        super().reset(objects, seed=None)   # OS entropy: another scene every time


class NoReason(LabRobot):
    def act(self, name, action):
        return Outcome(self.state(name), False, None, 0.0, 0.0)


@pytest.mark.parametrize("robot, words", [
    (NeverRendersBox, "perception never sees a box"),
    (MirroredFar, "far_right and far_left look swapped: regions mirrored"),
    (LyingState, "robot.state('object') contradicts the robot's own reports"),
    (OutOfDomain, "act('object', 'put_far_right') returned final_state nan, not a state of "
                  "the domain (near_left, near_right, far_left, far_right, floor)"),
    (RaisingAction, "act('object', 'slide_far_left') raised RuntimeError: gripper fault 17 "
                    "(trial: object 'object', kind cup, state near_left, action "
                    "slide_far_left, seed 0)"),
    (FloatDepth, "observe() returned a bad frame: depth must be uint16 millimetres, got "
                 "float32"),
    (BGRFrames, "the frames are BGR"),
    (Unseeded, "not deterministic under a seed (unseeded"),
    (NoReason, "returned completed=False with reason None"),
])
def test_each_broken_lab_robot_is_named(robot, words):
    with pytest.raises(ConformanceError) as info:
        check_robot(robot(), trials=1, actions=ACTIONS, name="tests:broken")
    message = str(info.value)
    assert message.startswith("check_robot: ") and words in message, message
    assert "\n" not in message


def test_the_camera_disagreement_names_kind_state_and_count():
    with pytest.raises(ConformanceError) as info:
        check_robot(MirroredFar(), trials=2, actions=ACTIONS)
    message = str(info.value)
    found = re.search(r"for a cup in far_right in (\d+) of (\d+) readings \(it saw far_left",
                      message)
    assert found and found[1] == found[2] and int(found[1]) >= 2, message


def test_the_lab_robot_passes_and_says_what_it_ran():
    report = check_robot(LabRobot(), trials=1)
    assert (report.kinds, report.starts, report.actions, report.seeds) == (2, 4, 10, 1)
    assert report.trials == 2 * 4 * 10 + 10          # and the determinism repeats
    assert report.misread == 0 and report.hook and report.demonstrations == 8
