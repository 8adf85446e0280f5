"""The boundary: whatever a robot returns is checked where it enters likeme, by every
loop. A broken lab robot (tests/lab/broken.py: wrong only on the box) stops ``explore``
with one line naming the factory, the call and the trial, exit 2, with the cup's trials
kept in the log, so that the fixed robot resumes -- in this process, with two worker
processes and on Ray; the Python loops and the Gymnasium env raise the same RobotError."""

from __future__ import annotations

import json

import numpy as np
import pytest

from examples.lab_robot import LabRobot
from likeme.base.errors import RobotError
from likeme.envs import TabletopEnv
from likeme.robot.boundary import CheckedRobot, checked
from tests.commands.cli_run import likeme
from tests.lab import broken

LAB = "examples/lab_robot/lab.toml"
#: Two actions keep a run to 16 trials: the cup's 8 first, then the box's.
ACTIONS = ("put_near_left", "slide_far_left")


def _explore(log, robot, *more):
    return likeme("explore", "--robot", robot, "--trials", 1, "--actions", *ACTIONS,
                  "--log", log, "--quiet", *more)


def _records(log):
    lines = log.read_text().splitlines()
    return [json.loads(line) for line in lines[1:]]


SLOW = pytest.mark.slow


@pytest.mark.parametrize("factory, words, kept", [
    ("nan_state", "act('object', 'put_near_left') returned final_state nan, not a state of "
                  "the domain (near_left, near_right, far_left, far_right, floor)", 8),
    pytest.param("unknown_state", "returned final_state 'shelf', not a state of the domain",
                 8, marks=SLOW),
    pytest.param("unknown_reason", "returned reason 'gremlins'; valid: None (completed), "
                 "ik_failed", 8, marks=SLOW),
    pytest.param("raising_act", "act('object', 'slide_far_left') raised RuntimeError: "
                 "gripper fault 17", 9, marks=SLOW),
    pytest.param("raising_reset", "raised OSError: the box's fixture is missing", 8,
                 marks=SLOW),
    pytest.param("float_depth", "observe() returned a bad frame: depth must be uint16 "
                 "millimetres", 8, marks=SLOW),
    pytest.param("wrong_type", "returned a str, not a likeme.robot.Outcome", 8, marks=SLOW),
])
def test_a_broken_robot_is_one_line_and_the_log_resumes(tmp_path, factory, words, kept):
    log = tmp_path / "lab.jsonl"
    done = _explore(log, f"tests.lab.broken:{factory}", "--workers", 1)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.splitlines()
    assert len(lines) == 1 and "Traceback" not in done.stderr, done.stderr
    line = lines[0]
    assert line.startswith(f"likeme explore: error: robot tests.lab.broken:{factory}: "), line
    assert words in line, line
    assert "(trial: object 'object', kind box, state near_left, action " in line, line
    assert ", seed " in line
    records = _records(log)
    assert len(records) == kept and [r["kind"] for r in records[:8]] == ["cup"] * 8
    again = _explore(log, "examples.lab_robot:make")
    assert again.returncode == 0, again.stderr
    assert f"explored 16 trials: {16 - kept} run now, {kept} reused" in again.stdout, \
        again.stdout


def test_two_workers_give_the_same_one_line(tmp_path):
    log = tmp_path / "lab.jsonl"
    done = _explore(log, "tests.lab.broken:nan_state", "--workers", 2)
    assert done.returncode == 2 and len(done.stderr.splitlines()) == 1, done.stderr
    assert "returned final_state nan" in done.stderr and "kind box" in done.stderr
    assert {r["kind"] for r in _records(log)} <= {"cup"}   # nothing of the box logged


@pytest.mark.parametrize("robot, words", [
    ("examples.lab_robt:make", "cannot import 'examples.lab_robt'"),
    ("tests.lab.broken:raising_factory", "robot tests.lab.broken:raising_factory: building "
                                         "it (FACTORY(domain=...)) raised ValueError: no "
                                         "robot on the bench today"),
    ("tests.lab.broken:exiting_factory", "robot tests.lab.broken:exiting_factory: building "
                                         "it (FACTORY(domain=...)) called sys.exit(0)"),
])
def test_a_factory_that_fails_in_two_workers_is_one_line(tmp_path, robot, words):
    done = _explore(tmp_path / "x.jsonl", robot, "--workers", 2, "--domain", LAB)
    assert done.returncode == 2, done.stderr
    assert len(done.stderr.splitlines()) == 1 and words in done.stderr, done.stderr


@pytest.mark.slow
def test_on_ray_too(tmp_path):
    pytest.importorskip("ray")
    log = tmp_path / "lab.jsonl"
    done = _explore(log, "tests.lab.broken:raising_act", "--executor", "ray", "--workers", 2)
    assert done.returncode == 2, done.stderr
    assert "raised RuntimeError: gripper fault 17 (trial: object 'object', kind box" \
        in done.stderr.splitlines()[-1], done.stderr
    assert "Traceback" not in done.stderr
    again = _explore(log, "examples.lab_robot:make", "--executor", "ray", "--workers", 2)
    assert again.returncode == 0 and "16 trials" in again.stdout, again.stderr


def test_the_gymnasium_env_checks_its_robot():
    env = TabletopEnv(broken.NanState, max_steps=3)
    env.reset(seed=0, options={"kind": "cup"})
    env.step(0)
    env.reset(seed=0, options={"kind": "box"})
    with pytest.raises(RobotError, match=r"returned final_state nan.*kind box"):
        env.step(0)


def test_imitate_checks_its_robot():
    from likeme import Model
    from likeme.loops.imitate import imitate

    robot = broken.NanState()
    model = Model.from_counts(np.round(robot.probabilities * 20), robot.domain.domain)
    with pytest.raises(RobotError, match=r"robot tests.lab.broken:NanState: act\('object', "
                                         r"'put_far_left'\) returned final_state nan.*\(trial: "
                                         r"object 'object', kind box, state near_right"):
        imitate(model, robot, kind="box", initial="near_left", final="far_left",
                motion="slide", robot_from="near_right", approach="goal_based", seed=3)


def test_checked_passes_through_and_is_idempotent():
    robot = LabRobot()
    wrapped = checked(robot, name="lab:make")
    assert checked(wrapped) is wrapped and isinstance(wrapped, CheckedRobot)
    assert wrapped.inner is robot and wrapped.probabilities is robot.probabilities
    wrapped.reset({"o": ("cup", "far_left")}, seed=1)
    assert wrapped.state("o") == "far_left"
    with pytest.raises(RobotError, match=r"robot lab:make: act\('o', 'fly'\) raised "
                                         r"UnknownNameError: act: unknown action 'fly'"):
        wrapped.act("o", "fly")
    plain = checked(object.__new__(type("NoHook", (), {"domain": robot.domain,
                                                       "camera": robot.camera})))
    assert not hasattr(plain, "state") and not hasattr(plain, "demonstrate")
