"""The loop commands through a real subprocess: explore / imitate / reproduce / demo."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from likeme.core import evaluate, learn
from tests.commands.cli_run import likeme


def _cli(*args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    return subprocess.run([sys.executable, "-m", "likeme.cli", *args], capture_output=True,
                          text=True, env=env, timeout=300)


@pytest.fixture(scope="module")
def model_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("model") / "gambit.json"
    learn("gambit").save(path)
    return path


def test_imitate_json_tells_the_episode(model_file):
    done = _cli("imitate", str(model_file), "--kind", "chicken", "--from", "left",
                "--to", "right", "--motion", "push", "--seed", "1", "--json")
    assert done.returncode == 0, done.stderr
    ep = json.loads(done.stdout)
    assert ep["demonstrated"] == {"initial": "left", "final": "right", "motion": "push"}
    assert ep["seen"]["initial"] == "left" and ep["seen"]["final"] == "right"
    assert ep["decision"]["goal"] == "right" and ep["performer"] in ("robot", "human")
    assert ep["result"] in ("left", "right", "off_table")
    if ep["performer"] == "robot":
        assert ep["decision"]["p_success"] >= ep["decision"]["tau"]


def test_imitate_story(model_file):
    # the story is the same whatever the robot: the scripted one spares a second simulator
    done = _cli("imitate", str(model_file), "--kind", "pear", "--from", "right", "--to",
                "left", "--motion", "place", "--seed", "2", "--robot",
                "likeme.testing:ScriptedRobot")
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert "robot saw: right -> left, place" in out and "goal posterior" in out
    assert "asks the human" in out and "tau 0.5): uncertain" in out  # 0.4 < tau here


def test_reproduce_from_a_model_predicted_only(tmp_path):
    done = _cli("reproduce", "--model", "gambit", "--executions", "0", "--quiet",
                "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    assert "Table I" in done.stdout and "report.html" in done.stdout
    table = json.loads((tmp_path / "table1.json").read_text())
    assert table["predicted"]["pear"]["place"]["trajectory"] == 0.225
    assert table["executed"] == {} and table["trials"] == 10
    expected = evaluate(learn("gambit"))  # any model: here the paper's, predicted only
    for kind, motions in expected.items():
        for motion, cells in motions.items():
            assert table["predicted"][kind][motion] == pytest.approx(cells, abs=1e-4)
    assert (tmp_path / "report.html").exists() and (tmp_path / "fig6.png").exists()


@pytest.mark.parametrize("args, word", [
    (["imitate", "missing-model.json"], "missing-model.json"),
    (["imitate", "{model}", "--kind", "banana"], "banana"),
    (["imitate", "{model}", "--to", "ceiling"], "ceiling"),
    (["imitate", "{model}", "--tau", "2"], "tau"),
    (["reproduce", "--model", "gambit", "--executions", "-1", "--out", "{tmp}"], "executions"),
    (["reproduce", "--model", "nothere.jsonl", "--out", "{tmp}"], "nothere.jsonl"),
    (["reproduce", "--model", "gambit", "--kinds", "banana", "--out", "{tmp}"], "banana"),
    (["demo", "--out", "{tmp}", "--tau", "5"], "tau"),
    (["demo", "--out", "{tmp}", "--workers", "0"], "workers"),
])
def test_bad_input_is_one_line_and_exit_2(args, word, model_file, tmp_path):
    args = [a.format(model=model_file, tmp=tmp_path) for a in args]
    done = likeme(*args)  # in this process: validation needs no interpreter of its own
    assert done.returncode == 2, (args, done.stdout, done.stderr)
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and word in lines[0] and "Traceback" not in done.stderr
