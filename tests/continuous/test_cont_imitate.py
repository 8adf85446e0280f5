"""likeme imitate with a continuous model: the goal is a place, from a script or a recording."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from likeme.cli import main
from likeme.continuous.store import save_model
from likeme.core import learn
from likeme.loops.imitate_place import imitate_place, seen_at, seen_recording
from likeme.loops.trial import OBJECT, start_scene
from likeme.perception import save_recording
from likeme.testing import ScriptedRobot

DOMAIN = "likeme/data/domains/continuous.toml"
ROBOT = "likeme.testing:ScriptedRobot"


@pytest.fixture(scope="module")
def model_file(tmp_path_factory, small_model, small_log) -> Path:
    path = tmp_path_factory.mktemp("imitate") / "m.json"
    save_model(path, counts=learn(small_log, domain=small_model.spec.domain),
               continuous=small_model)
    return path


def _run(capsys, *argv: str) -> tuple[int, str, str]:
    try:
        code = main(list(argv))
    except SystemExit as exc:
        code = int(exc.code or 0)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_the_robot_puts_it_where_the_human_put_it(small_model, spec) -> None:
    robot = ScriptedRobot(domain=spec)
    seen = seen_at(robot, kind="lemon", initial="left", motion=spec.motion(lifted=True),
                   point=(0.12, -0.25), seed=4)
    assert np.hypot(*(np.array(seen.end) - (0.12, -0.25))) < 0.02      # the camera's view
    ep = imitate_place(small_model, robot, kind="lemon", seen=seen, robot_from="right",
                       seed=5)
    assert ep.performer == "robot" and ep.decision["reason"] == "confident"
    assert np.hypot(*(np.array(ep.own) - seen.start)) > 0.05          # its own start
    assert ep.success and ep.error < 0.03
    # tau above any success: it asks, and the human puts it at the point it aims for
    asked = imitate_place(small_model, robot, kind="lemon", seen=seen, robot_from="right",
                          seed=5, tau=1.0)
    assert asked.performer == "human" and asked.decision["ask_human"] and asked.success


def test_imitate_reads_positions_from_a_recording(tmp_path, capsys, model_file, spec) -> None:
    robot = ScriptedRobot(domain=spec)
    start_scene(robot, "pear", "left", seed=2)
    background = robot.observe_background()
    frames = robot.demonstrate_at(OBJECT, motion=spec.motion(lifted=True), point=(0.15, -0.2))
    folder = save_recording(tmp_path / "rec", robot.camera, background, frames)
    seen = seen_recording(folder, domain=spec)
    assert np.hypot(*(np.array(seen.end) - (0.15, -0.2))) < 0.02
    code, out, err = _run(capsys, "imitate", str(model_file), "--kind", "pear",
                          "--recording", str(folder), "--robot", ROBOT, "--domain", DOMAIN,
                          "--json")
    assert code == 0, err
    r = json.loads(out)
    assert np.hypot(*(np.array(r["goal"]["aim"]) - seen.end)) < 0.01
    assert r["action"]["name"] in ("place_at", "push_along") and "p_success" in r
    assert r["performer"] == "robot" and r["success"]


def test_imitate_scripts_a_point_and_tells_the_story(capsys, model_file) -> None:
    code, out, err = _run(capsys, "imitate", str(model_file), "--kind", "chicken",
                          "--to=0.1,-0.2", "--robot", ROBOT, "--domain", DOMAIN)
    assert code == 0, err
    assert "goal: within 3 cm of" in out and "from where the human put it" in out
    code, _, err = _run(capsys, "imitate", str(model_file), "--kind", "chicken",
                        "--to=0.1,-0.2", "--tolerance", "7", "--robot", ROBOT,
                        "--domain", DOMAIN)
    assert code == 2 and "--tolerance '7'" in err


def test_watch_gives_the_goal_point_of_each_move(tmp_path, capsys, model_file, spec) -> None:
    robot = ScriptedRobot(domain=spec)
    start_scene(robot, "lemon", "right", seed=6)
    background = robot.observe_background()
    frames = robot.demonstrate_at(OBJECT, motion=spec.motion(lifted=True), point=(-0.1, 0.25))
    folder = save_recording(tmp_path / "rec", robot.camera, background, frames)
    code, out, err = _run(capsys, "watch", str(folder), "--domain", DOMAIN, "--model",
                          str(model_file), "--kind", "lemon", "--json")
    assert code == 0, err
    moved = [o for o in json.loads(out)["objects"] if "goal" in o]
    assert len(moved) == 1
    assert np.hypot(*(np.array(moved[0]["goal"]["aim"]) - (-0.1, 0.25))) < 0.02
    code, out, err = _run(capsys, "watch", str(folder), "--domain", DOMAIN, "--model",
                          str(model_file), "--kind", "lemon")
    assert code == 0 and "goal of o" in out and "within 3 cm of" in out
    code, _, err = _run(capsys, "watch", str(folder), "--domain", DOMAIN, "--kind", "lemon")
    assert code == 2 and "give --model" in err
