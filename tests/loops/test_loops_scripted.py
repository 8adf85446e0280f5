"""The loops without the simulator: ScriptedRobot runs explore -> learn -> imitate ->
reproduce, in Python and through the CLI (``--robot tests.robots:make``)."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from likeme.base.errors import DataError
from likeme.commands.imitate import story
from likeme.core import evaluate, learn
from likeme.experiments import ReproduceSettings, reproduce
from likeme.loops.explore import ExploreSettings, RobotFactory, explore
from likeme.loops.imitate import Demonstration, imitate, watch_recording
from likeme.perception import look_at, save_recording
from likeme.perception.synthetic import Demonstrator, Ellipsoid, demonstration, render
from likeme.testing import ScriptedRobot

ROOT = Path(__file__).resolve().parents[2]
ROBOT = "tests.robots:make"


def _cli(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "likeme.cli", *args], capture_output=True,
                          text=True, env=env, cwd=cwd, timeout=300)


@pytest.fixture(scope="module")
def explored(tmp_path_factory):
    log = tmp_path_factory.mktemp("scripted") / "explore.jsonl"
    return explore(ScriptedRobot, settings=ExploreSettings(log=log, kinds=["pear"], trials=3,
                                                           seed=0))


@pytest.mark.slow
def test_explore_learn_imitate_reproduce(explored, tmp_path):
    assert explored.ran == 36 and explored.n_disagreements == 0  # the camera sees true
    header = json.loads(explored.log.read_text().splitlines()[0])
    assert header["format"] == "likeme-exploration-log" and header["source"] == "paper"
    model = learn(explored.log)  # the log says its domain: no --domain needed
    assert int(model.counts.sum()) == 36
    robot = ScriptedRobot()
    ep = imitate(model, robot, demonstration=Demonstration(
        kind="pear", initial="left", final="right", motion="place"), seed=1)
    assert (ep.seen.initial, ep.seen.final, ep.seen.motion) == ("left", "right", "place")
    assert ep.current == "left" and ep.target == "right"
    assert ep.performer == ("human" if ep.decision.ask_human else "robot")
    assert ep.success == ((ep.result_true or ep.result) == "right")
    gambit = learn("gambit")
    result = reproduce(out=tmp_path, model=gambit, robot=ScriptedRobot,
                       settings=ReproduceSettings(kinds=["pear"], executions=1, seed=0))
    assert result.executed.disagreements == 0
    predicted = evaluate(gambit)["pear"]
    for motion, row in result.executed.rates["pear"].items():
        assert set(row) == {"trajectory", "goal_based", "interactive"}
        assert row["interactive"] >= row["goal_based"] - 1e-9  # asking only helps here
        assert abs(row["interactive"] - predicted[motion]["interactive"]) <= 0.5
    assert (tmp_path / "report.html").exists()


@pytest.mark.slow
def test_imitate_a_recorded_demonstration(tmp_path):
    human = ScriptedRobot()
    human.reset({"object": ("lemon", "right")}, seed=3)
    background = human.observe_background()
    frames = human.demonstrate("object", motion="push", target="left")
    folder = save_recording(tmp_path / "rec", human.camera, background, frames)
    seen = watch_recording(folder)
    assert (seen.initial, seen.final, seen.motion) == ("right", "left", "push")
    ep = imitate(learn("gambit"), ScriptedRobot(),
                 demonstration=Demonstration(kind="lemon", seen=seen), seed=0)
    assert ep.demonstrated is None and ep.current == "right" and ep.target == "left"
    done = _cli("imitate", "gambit", "--kind", "lemon", "--recording", str(folder),
                "--robot", ROBOT, "--json")
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert out["seen"]["initial"] == "right" and out["seen"]["final"] == "left"
    assert out["demonstrated"] is None and out["target"] == "left"
    assert not out["seen"]["uncertain"] and out["decision"]["reason"] != "perception-uncertain"


@pytest.mark.slow
def test_imitate_asks_about_an_object_left_on_the_region_line(tmp_path):
    """A seeded ray-cast recording: the lemon pushed from right to rest on the line between
    right and left. ``likeme imitate`` asks the person (the paper's model alone would have
    the robot push it, P = 0.6), and the episode says why."""
    camera = look_at((-0.5, 0.0, 1.5), (0.0, 0.0, 0.0), up=(1, 0, 0))
    pear = Ellipsoid((0.05, 0.28, 0.03), (0.05, 0.03, 0.03), (120, 180, 60), yaw=0.5)
    lemon = Ellipsoid((-0.2, -0.25, 0.04), (0.04, 0.04, 0.04), (230, 210, 40))
    rng = np.random.default_rng(3)
    frames = demonstration(camera, (pear, lemon), mover=1, target=(-0.2, 0.002),
                           lifted=False, rng=rng, person=Demonstrator(push="fingertips"))
    folder = save_recording(tmp_path / "rec", camera, render(camera, rng=rng, noise_mm=2.0),
                            frames)
    done = _cli("imitate", "gambit", "--kind", "lemon", "--recording", str(folder),
                "--robot", ROBOT, "--json")
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert out["seen"]["uncertain"] and out["seen"]["confidence"] < 0.75
    assert out["seen"]["doubts"] == ["rests near a line between states"]
    assert out["decision"]["reason"] == "perception-uncertain" and out["performer"] == "human"
    assert out["decision"]["action"] == "push_left" and out["decision"]["p_success"] >= 0.5
    assert [(m["do"], m["reason"]) for m in out["steps"]] == [("ask", "perception-uncertain")]
    text = story(imitate(learn("gambit"), ScriptedRobot(), demonstration=Demonstration(
        kind="lemon", seen=watch_recording(folder)), seed=0))
    assert "uncertain (confidence 0.50: rests near a line between states)" in text[0]
    assert "asks the person rather than act (perception-uncertain)" in text[3]


@pytest.mark.slow
def test_cli_on_a_robot_from_a_module(tmp_path):
    log, model = tmp_path / "log.jsonl", tmp_path / "model.json"
    done = _cli("explore", "--robot", ROBOT, "--kinds", "chicken", "--trials", "1",
                "--workers", "1", "--quiet", "--log", str(log))
    assert done.returncode == 0, done.stderr
    assert "explored 12 trials" in done.stdout
    done = _cli("learn", str(log), "-o", str(model))
    assert done.returncode == 0, done.stderr
    # --robot is --robot, not an abbreviation of --robot-from
    done = _cli("imitate", str(model), "--kind", "chicken", "--robot", ROBOT, "--json")
    assert done.returncode == 0, done.stderr
    ep = json.loads(done.stdout)
    assert ep["current"] == ep["demonstrated"]["initial"] == "left"


@pytest.mark.parametrize("robot, words", [
    ("tests.robots", "expected MODULE:FACTORY"),
    ("tests.nothere:make", "cannot import 'tests.nothere'"),
    ("tests.robots:nothing", "has no callable 'nothing'"),
    ("tests.robots:NOT_CALLABLE", "has no callable 'NOT_CALLABLE' (found int)"),
])
def test_a_bad_robot_is_named(robot, words):
    with pytest.raises(DataError, match=re.escape(words)):
        RobotFactory(robot).spec()


def test_a_factory_without_domain_keyword_is_told_so():
    four = ROOT / "examples/domains/four-regions.toml"
    with pytest.raises(DataError, match="takes no domain= keyword"):
        RobotFactory("tests.robots:make_paper", domain=four)()
    assert RobotFactory("tests.robots:make_paper").spec().source == "paper"


@pytest.mark.slow
def test_a_bad_robot_is_one_line_and_exit_2():
    done = _cli("imitate", "gambit", "--robot", "tests.nothere:make")
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "--robot tests.nothere:make: cannot import" in lines[0]


def test_a_log_from_another_domain_is_refused(explored, tmp_path):
    other = tmp_path / "one-kind.toml"
    other.write_text((ROOT / "likeme/data/domains/paper.toml").read_text()
                     .replace("[kinds.chicken]", "[kinds.hen]"))
    done = _cli("explore", "--robot", ROBOT, "--domain", str(other), "--trials", "1",
                "--kinds", "pear", "--workers", "1", "--quiet", "--log", str(explored.log))
    assert done.returncode == 2
    assert "explored in another domain (paper)" in done.stderr, done.stderr


def test_another_domain_from_file_to_robot(tmp_path):
    four = ROOT / "examples/domains/four-regions.toml"
    log = tmp_path / "four.jsonl"
    result = explore(RobotFactory(ROBOT, domain=four), settings=ExploreSettings(
        log=log, kinds=["mug"], states=["centre"], trials=2, seed=0))
    assert result.ran == 16 and result.n_disagreements == 0
    model = learn(log)  # no domain given: the log's header has it
    assert model.domain.states == ("left", "centre", "right", "off_table")
    assert model.transitions.proba("mug", "centre", "push_left")["left"] == 1.0
    human = ScriptedRobot(domain=four)
    human.reset({"object": ("mug", "left")}, seed=2)
    background = human.observe_background()
    frames = human.demonstrate("object", motion="push", target="centre")
    folder = save_recording(tmp_path / "rec", human.camera, background, frames)
    done = _cli("watch", str(folder), "--domain", str(four), "--json")
    assert done.returncode == 0, done.stderr
    moved = [o for o in json.loads(done.stdout)["objects"] if o["motion"] != "none"]
    assert [(o["initial"], o["final"], o["motion"]) for o in moved] == [
        ("left", "centre", "push")]
    with pytest.raises(Exception, match="kind 4 is 'mug' in the model but missing on the robot"):
        imitate(model, ScriptedRobot(), demonstration=Demonstration(
            kind="mug", seen=watch_recording(folder, domain=four)))
