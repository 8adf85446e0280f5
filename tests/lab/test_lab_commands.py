"""Every command on a lab's own robot (examples/lab_robot: its own camera, a rectangular
table of four quadrants and the floor, a cup and a box, ``put_*``/``slide_*`` actions,
``lift``/``slide`` motions, its own rules), through a real subprocess, each asserting
what it printed or wrote -- not only its exit status."""

from __future__ import annotations

import json

import pytest

from examples.lab_robot import DOMAIN_FILE, LabRobot
from likeme.perception import save_recording
from tests.commands.cli_run import likeme

pytestmark = pytest.mark.slow

ROBOT = ("--robot", "examples.lab_robot:make")
LAB = LabRobot().domain
STATES, ACTIONS = LAB.domain.states, LAB.domain.actions

#: Trials per kind, start state and action of the shared log: 2 x 4 x 10 x 4 = 320 trials.
TRIALS = 4


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """The lab robot explored (two workers) and learned, and one recorded demonstration
    (the person lifts a cup from near_left to far_right)."""
    d = tmp_path_factory.mktemp("lab")
    log, model = d / "lab.jsonl", d / "model.json"
    done = likeme("explore", *ROBOT, "--trials", TRIALS, "--workers", 2, "--log", log,
                  "--quiet")
    n = 2 * 4 * 10 * TRIALS
    assert done.returncode == 0, done.stderr
    assert f"explored {n} trials: {n} run now, 0 reused" in done.stdout
    assert f"perception disagreed with ground truth on 0 of {n} final states" in done.stdout
    learned = likeme("learn", log, "-o", model)
    assert learned.returncode == 0, learned.stderr
    assert f"{n} trials, 2 kinds, 5 states, 10 actions" in learned.stdout
    robot = LabRobot()
    robot.reset({"cup": ("cup", "near_left")}, seed=4)
    background = robot.observe_background()
    frames = robot.demonstrate("cup", motion="lift", target="far_right")
    recording = save_recording(d / "demo", robot.camera, background, frames)
    return {"dir": d, "log": log, "model": model, "recording": recording}


def test_check_robot():
    done = likeme("check-robot", *ROBOT[1:], "--trials", 1)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("examples.lab_robot:make conforms")
    assert "2 kinds x 4 start states x 10 actions x 1 seeds" in done.stdout
    assert "8 demonstrations watched back right" in done.stdout


def test_show(lab):
    done = likeme("show", lab["model"])
    assert done.returncode == 0, done.stderr
    for name in ("cup", "box", *STATES, *ACTIONS):
        assert name in done.stdout
    row = next(line for line in done.stdout.splitlines()
               if line.split()[:2] == ["near_left", "put_floor"])
    assert row.split()[2] == str(TRIALS)


def test_infer_with_a_plan(lab):
    done = likeme("infer", lab["model"], "--kind", "cup", "--from", "near_left", "--to",
                  "far_right", "--current", "near_right", "--horizon", 2, "--json")
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    posterior = out["goal_posterior"] if "goal_posterior" in out else out["decision"][
        "goal_posterior"]
    assert max(posterior, key=posterior.get) == "far_right"
    assert set(posterior) == set(LAB.domain.goal_names)


def test_infer_a_scene_with_the_labs_rules(lab):
    scene = lab["dir"] / "scene.json"
    scene.write_text(json.dumps({"objects": [
        {"name": "c1", "kind": "cup", "initial": "near_left", "final": "far_left"},
        {"name": "b1", "kind": "box", "initial": "far_right", "final": "near_right"},
        {"name": "c2", "kind": "cup", "initial": "near_right"}]}))
    done = likeme("infer", lab["model"], "--scene", scene, "--domain", DOMAIN_FILE, "--json")
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert set(out["rules"]) == {"all_near_left", "all_far_right", "cups_far_left",
                                 "sort_by_kind"}
    assert out["rule"] == "sort_by_kind" and out["rules"]["all_near_left"] < 0.01
    assert {t["name"] for t in out["plan"]["tasks"]} == {"c2"}


@pytest.mark.parametrize("horizon", [1, 2])
def test_imitate_one_step_and_closed_loop(lab, horizon):
    done = likeme("imitate", lab["model"], *ROBOT, "--kind", "cup", "--from", "near_left",
                  "--to", "far_right", "--motion", "lift", "--horizon", horizon, "--json")
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert out["seen"]["initial"] == "near_left" and out["seen"]["final"] == "far_right"
    assert out["seen"]["motion"] == "lift"
    assert out["target"] == "far_right" and out["result"] == out["result_true"]
    assert 1 <= len(out["steps"]) <= horizon
    assert all(s["action"] in ACTIONS for s in out["steps"] if s["do"] != "ask")


def test_imitate_a_recording_and_watch_it(lab):
    done = likeme("imitate", lab["model"], *ROBOT, "--recording", lab["recording"],
                  "--kind", "cup", "--json")
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert (out["seen"]["initial"], out["seen"]["final"]) == ("near_left", "far_right")
    assert out["target"] == "far_right"
    watched = likeme("watch", lab["recording"], "--domain", DOMAIN_FILE, "--json")
    assert watched.returncode == 0, watched.stderr
    objects = json.loads(watched.stdout)["objects"]
    assert [(o["initial"], o["final"], o["motion"]) for o in objects] == [
        ("near_left", "far_right", "lift")]


def test_fit_appearance(lab):
    out = lab["dir"] / "appearance.json"
    done = likeme("fit-appearance", *ROBOT, "--trials", 3, "--out", out)
    assert done.returncode == 0, done.stderr
    fitted = json.loads(out.read_text())
    assert set(json.dumps(fitted).split('"')) >= {"cup", "box"}


def test_evaluate(lab):
    done = likeme("evaluate", lab["model"], "--json")
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert "cup" in json.dumps(out) and "box" in json.dumps(out)


def test_reproduce_with_executions(lab):
    out = lab["dir"] / "report"
    done = likeme("reproduce", "--model", lab["model"], *ROBOT, "--executions", 1,
                  "--workers", 1, "--out", out, "--quiet")
    assert done.returncode == 0, done.stderr
    table = (out / "table1.md").read_text()
    rows = [line for line in table.splitlines() if line.startswith(("| Cup |", "| Box |"))]
    assert len(rows) == 2 * 2, table          # cup and box under each of lift and slide
    assert "**Lift Demonstration**" in table and "**Slide Demonstration**" in table
    assert "run 1 times per demonstration on examples.lab_robot:make" in table
    for row in rows:   # predicted / executed for each of the three approaches
        cells = [c.strip() for c in row.strip("|").split("|")[1:]]
        assert len(cells) == 3 and all(len(c.split(" / ")) == 2 for c in cells), row
        assert all(0 <= float(x) <= 1 for c in cells for x in c.split(" / ")), row


def test_demo(lab):
    out = lab["dir"] / "demo-out"
    done = likeme("demo", *ROBOT, "--trials", 1, "--executions", 1, "--workers", 1,
                  "--out", out)
    assert done.returncode == 0, done.stderr
    assert (out / "table1.md").read_text().strip()


@pytest.mark.parametrize("fmt", ["bif", "xmlbif"])
def test_export(lab, fmt):
    path = lab["dir"] / f"model.{fmt}"
    done = likeme("export", lab["model"], "--format", fmt, "-o", path)
    assert done.returncode == 0, done.stderr
    text = path.read_text()
    for name in ("near_left", "far_right", "floor", "put_far_left", "slide_near_right"):
        assert name in text


def test_export_lerobot(lab):
    out = lab["dir"] / "lerobot"
    done = likeme("export-lerobot", lab["log"], "--domain", DOMAIN_FILE, "-o", out)
    assert done.returncode == 0, done.stderr
    n = 2 * 4 * 10 * TRIALS
    assert f"LeRobot v3.0, {n} episodes, {2 * n} frames, 5 tasks (near_left, near_right, " \
           "far_left, far_right, floor)" in done.stdout, done.stdout
    info = json.loads((out / "meta" / "info.json").read_text())
    assert info["total_episodes"] == n
