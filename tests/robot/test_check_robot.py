"""check_robot: the simulator and ScriptedRobot pass; each way of breaking the protocol is
named."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from likeme.robot import Outcome
from likeme.testing import ConformanceError, ScriptedRobot, check_robot


def test_scripted_robot_passes():
    report = check_robot(ScriptedRobot())
    assert report.trials == 3 * 2 * 6 * 3 + 6 and report.misread == 0
    assert report.demonstrations == 2 * 2


@pytest.mark.slow
def test_simulator_passes(table):
    dom = table.domain.domain
    push = next(a for a in dom.actions if table.domain.actions[a].skill == "push")
    report = check_robot(table, trials=1, actions=[dom.actions[0], push])
    assert report.trials == 3 * 2 * 2 + 2 and report.readings > report.trials


class NoBackground(ScriptedRobot):
    def __getattribute__(self, name):
        if name == "observe_background":
            raise AttributeError(name)
        return super().__getattribute__(name)


class NamesOnly(ScriptedRobot):
    @property
    def domain(self):
        return self._spec.domain  # a core.Domain, not a DomainSpec


class SmallFrames(ScriptedRobot):
    def observe(self):
        frame = super().observe()
        return dataclasses.replace(frame, color=frame.color[:-2], depth=frame.depth[:-2])


class IgnoresSeed(ScriptedRobot):
    calls = 0

    def reset(self, objects, *, seed=None):
        IgnoresSeed.calls += 1
        super().reset(objects, seed=IgnoresSeed.calls)


class WrongOutcome(ScriptedRobot):
    def act(self, name, action):
        done = super().act(name, action)
        return dataclasses.replace(done, final_state="ceiling")


class FailsWithoutReason(ScriptedRobot):
    def act(self, name, action):
        return Outcome(self.state(name), False, None, 0.0, 0.0)


class LyingTruth(ScriptedRobot):
    def state(self, name):
        states = self.domain.domain.states
        return states[(states.index(super().state(name)) + 1) % len(states)]


class MirroredCamera(ScriptedRobot):
    @property
    def camera(self):  # renders with the true pose, tells a mirrored one: y is -y
        pose = self._camera.camera_to_table.copy()
        pose[1, :] *= -1
        pose[:, 1] *= -1
        return dataclasses.replace(self._camera, camera_to_table=pose)


@pytest.mark.parametrize("robot, words", [
    (NoBackground, "no 'observe_background'"),
    (NamesOnly, "robot.domain must be a likeme.spec.DomainSpec"),
    (SmallFrames, "observe() returned a bad frame: image is 160x118 but the camera says "
                  "160x120"),
    (WrongOutcome, "returned final_state 'ceiling', not a state of the domain"),
    (FailsWithoutReason, "returned completed=False with reason None"),
    (LyingTruth, "robot.state('object') contradicts the robot's own reports"),
    (MirroredCamera, "left and right look swapped: regions mirrored, or the camera pose"),
    (IgnoresSeed, "not deterministic under a seed"),
])
def test_each_problem_is_named(robot, words):
    with pytest.raises(ConformanceError) as info:
        check_robot(robot(), trials=1, actions=["push_right"])
    message = str(info.value)
    assert message.startswith("check_robot: ") and words in message, message
    assert "\n" not in message


def test_unknown_action_to_check_is_refused():
    with pytest.raises(Exception, match="fly"):
        check_robot(ScriptedRobot(), actions=["fly"])


def test_frames_are_deterministic_and_depth_mostly_valid():
    a, b = ScriptedRobot(), ScriptedRobot()
    for r in (a, b):
        r.reset({"o": ("lemon", "right")}, seed=7)
    fa, fb = a.observe(), b.observe()
    assert np.array_equal(fa.depth, fb.depth) and np.array_equal(fa.color, fb.color)
    assert np.count_nonzero(fa.depth) / fa.depth.size > 0.9
