"""The core commands through a real subprocess: learn, infer, evaluate, show, and every
bad input the issue lists (one stderr line, exit 2, no traceback)."""

from __future__ import annotations

import json

import pytest

from tests.commands.cli_run import likeme

LINE = '{"kind": "pear", "state": "left", "action": "push_right", "next_state": "right"}'


@pytest.fixture(scope="module")
def model(tmp_path_factory):
    path = tmp_path_factory.mktemp("m") / "model.json"
    proc = likeme("learn", "gambit", "-o", path)
    assert proc.returncode == 0, proc.stderr
    assert "540 trials" in proc.stdout and path.exists()
    return path


def test_evaluate_prints_table_one(model):
    proc = likeme("evaluate", model)
    assert proc.returncode == 0, proc.stderr
    rows = {tuple(line.split()[:2]): line.split()[2:] for line in proc.stdout.splitlines()[2:]}
    assert rows[("place", "pear")] == ["0.2250", "0.6750", "0.8250"]
    assert rows[("push", "pear")] == ["0.6750", "0.6750", "0.8250"]  # the paper prints 0.725
    assert rows[("push", "chicken")] == ["0.7250", "0.8000", "0.8000"]
    js = json.loads(likeme("evaluate", model, "--json", "--tau", "0.5").stdout)
    assert js["tau"] == 0.5
    assert js["rates"]["lemon"]["place"] == pytest.approx(
        {"trajectory": 0.525, "goal_based": 0.675, "interactive": 0.675})


def test_infer_human_and_json(model):
    proc = likeme("infer", model, "--kind", "pear", "--from", "right", "--to", "left")
    assert proc.returncode == 0, proc.stderr
    assert "push_left" in proc.stdout and "ask the human (uncertain" in proc.stdout
    js = json.loads(likeme("infer", model, "--kind", "pear", "--from", "right", "--to", "left",
                           "--current", "off_table", "--json").stdout)
    assert js["action"] is None and js["reason"] == "impossible" and js["p_success"] == 0
    assert js["goal"] == "left" and js["goal_posterior"]["left"] == pytest.approx(0.8824, abs=1e-4)
    assert js["current"] == "off_table" and js["tau"] == 0.5
    assert set(js) == {"kind", "initial", "final", "current", "goal", "goal_posterior", "action",
                       "action_posterior", "p_success", "ask_human", "reason", "tau", "horizon",
                       "plan", "p_lower", "confidence"}
    assert js["p_lower"] is None and js["confidence"] is None  # no --confidence: today's


def test_show_lists_every_kind(model):
    proc = likeme("show", model)
    assert proc.returncode == 0, proc.stderr
    for kind in ("pear", "lemon", "chicken"):
        assert f"\n{kind}\n" in proc.stdout
    assert "push_off_table" in proc.stdout and "0.7000" in proc.stdout


def test_learn_from_a_log_marks_unexplored(tmp_path):
    log = tmp_path / "log.jsonl"
    log.write_text(LINE + "\n")
    proc = likeme("learn", log, "-o", tmp_path / "m.json", "--prior", "0.5")
    assert proc.returncode == 0, proc.stderr
    assert "unexplored (kind, state, action): 53 of 54" in proc.stdout
    assert "unexplored" in likeme("show", tmp_path / "m.json").stdout


BAD_LOG = {
    "malformed.jsonl": (LINE + "\n" + '{"kind": "pear",' + "\n",
                        "malformed.jsonl:2: not valid JSON"),
    "unknown.jsonl": (LINE.replace('"left"', '"middle"') + "\n", "unknown state 'middle'"),
    "negative.csv": ("kind,state,action,next_state,count\npear,left,push_left,left,-3\n",
                     "negative.csv:2: count must be a non-negative integer, got -3"),
    "fraction.csv": ("kind,state,action,next_state,count\npear,left,push_left,left,0.5\n",
                     "fraction.csv:2: count must be a non-negative integer"),
    "nocolumn.csv": ("kind,state,action,count\npear,left,push_left,1\n",
                     "nocolumn.csv:1: missing column 'next_state'"),
}


def _assert_one_line_error(proc, match):
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert match in lines[0], lines[0]


@pytest.mark.parametrize("name", sorted(BAD_LOG))
def test_learn_bad_input_leaves_the_model_unchanged(tmp_path, model, name):
    text, match = BAD_LOG[name]
    (tmp_path / name).write_text(text)
    out = tmp_path / "out.json"
    out.write_bytes(model.read_bytes())
    _assert_one_line_error(likeme("learn", tmp_path / name, "-o", out), match)
    assert out.read_bytes() == model.read_bytes()


def test_learn_missing_file_and_bad_domain(tmp_path):
    _assert_one_line_error(likeme("learn", tmp_path / "none.jsonl", "-o", tmp_path / "m.json"),
                           "none.jsonl: no such file")
    (tmp_path / "d.toml").write_text('states = ["a"]\n')
    _assert_one_line_error(likeme("learn", "gambit", "--domain", tmp_path / "d.toml",
                                  "-o", tmp_path / "m.json"), "missing key 'actions'")
    assert not (tmp_path / "m.json").exists()


def test_bad_model_files(tmp_path, model):
    text = model.read_text()
    cases = {
        "truncated.json": (text[: len(text) // 2], "not valid JSON"),
        "foreign.json": ('{"format": "something-else"}', "not a likeme model file"),
        "future.json": (text.replace('"version":1', '"version":7'),
                        "unsupported model version 7"),
        "negative.json": (text.replace("[10,0,0]", "[-10,0,0]", 1), "integer, got -10"),
    }
    for name, (body, match) in cases.items():
        (tmp_path / name).write_text(body)
        _assert_one_line_error(likeme("evaluate", tmp_path / name), match)
    _assert_one_line_error(likeme("show", tmp_path / "missing.json"), "no such model file")


def test_infer_and_evaluate_bad_arguments(model):
    base = ["infer", model, "--from", "left", "--to", "right"]
    _assert_one_line_error(likeme(*base, "--kind", "apple"),
                           "unknown kind 'apple'; valid: pear, lemon, chicken")
    _assert_one_line_error(likeme(*base, "--kind", "pear", "--tau", "1.5"), "tau must be in [0, 1]")
    _assert_one_line_error(likeme("evaluate", model, "--tau", "abc"), "tau must be a number")
    _assert_one_line_error(likeme("learn", "gambit", "--prior", "-1", "-o", model),
                           "prior must be a number in 0..1000000, aimed, shared, shared-tilt "
                           "or shared-alike")
