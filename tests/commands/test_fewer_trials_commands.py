"""A new kind explored next to known ones with the shared belief and the teacher's
demonstrations, through the real CLI (scripted robot), and the shared model learned."""

from __future__ import annotations

import json

import pytest
from cli_run import likeme

ROBOT = ("--robot", "likeme.testing:ScriptedRobot")


def _one_line_error(proc, match):
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr and match in lines[0], lines


@pytest.mark.slow
def test_a_new_kind_is_explored_with_the_shared_belief_for_the_teacher(tmp_path):
    log = tmp_path / "explore.jsonl"
    known = likeme("explore", *ROBOT, "--kinds", "pear", "lemon", "--trials", "2", "--log",
                   log, "--quiet")
    assert known.returncode == 0, known.stderr
    demos = tmp_path / "demos.jsonl"
    demos.write_text(json.dumps({"kind": "chicken", "initial": "left", "final": "right"})
                     + "\n\n" + json.dumps({"kind": "chicken", "initial": "left",
                                            "final": "right", "note": "ignored"}) + "\n")
    new = likeme("explore", *ROBOT, "--kinds", "chicken", "--budget", "16", "--belief",
                 "shared", "--teacher", demos, "--log", log, "--quiet")
    assert new.returncode == 0, new.stderr
    records = [json.loads(line) for line in log.read_text().splitlines()[1:]]
    chicken = [r for r in records if r["kind"] == "chicken"]
    assert len(chicken) == 16 and len(records) == 16 + 2 * 2 * 6 * 2
    learned = likeme("learn", log, "--prior", "shared", "-o", tmp_path / "m.json")
    assert learned.returncode == 0 and "prior shared (strength" in learned.stdout
    assert json.loads((tmp_path / "m.json").read_text())["version"] == 2


def test_a_bad_teacher_file_is_one_line(tmp_path):
    log = tmp_path / "explore.jsonl"
    demos = tmp_path / "demos.jsonl"
    demos.write_text(json.dumps({"kind": "chicken", "initial": "left", "final": "moon"}) + "\n")
    _one_line_error(likeme("explore", *ROBOT, "--budget", "40", "--teacher", demos, "--log",
                           log, "--quiet"), f"{demos}:1: ")
    demos.write_text(json.dumps({"kind": "chicken", "initial": 3, "final": "left"}) + "\n")
    _one_line_error(likeme("explore", *ROBOT, "--budget", "40", "--teacher", demos, "--log",
                           log, "--quiet"), "key 'initial' must be a name")
    _one_line_error(likeme("explore", *ROBOT, "--trials", "1", "--teacher", demos, "--log",
                           log, "--quiet"), "--teacher needs --budget")
    _one_line_error(likeme("learn", "gambit", "--prior", "share", "-o", tmp_path / "m.json"),
                    "aimed, shared, shared-tilt or shared-alike, got 'share'")


def test_imitate_with_a_teacher_spends_trials_every_demonstration(tmp_path):
    log, demos = tmp_path / "explore.jsonl", tmp_path / "demos.jsonl"
    assert likeme("explore", *ROBOT, "--trials", "1", "--log", log, "--quiet").returncode == 0
    for kind, budget in (("lemon", "8"), ("lemon", "4")):
        run = likeme("imitate", log, *ROBOT, "--kind", kind, "--from", "left", "--to", "right",
                     "--budget", budget, "--teacher", demos)
        assert run.returncode == 0, run.stderr
        assert "most likely next: lemon left -> right" in run.stdout
        assert "then it watches again and decides:" in run.stdout
    plans = [json.loads(line).get("plan") for line in log.read_text().splitlines()[1:]]
    assert plans.count("teacher 1") == 8 and plans.count("teacher 2") == 4
    assert [json.loads(line)["kind"] for line in demos.read_text().splitlines()] == [
        "lemon", "lemon"]
    _one_line_error(likeme("imitate", "gambit", *ROBOT, "--budget", "4", "--teacher", demos),
                    "--budget appends trials to an exploration log")


def test_shared_alike_weights_the_kinds_by_the_domain_file(tmp_path):
    log = tmp_path / "explore.jsonl"
    assert likeme("explore", *ROBOT, "--trials", "2", "--log", log, "--quiet").returncode == 0
    learned = likeme("learn", log, "--prior", "shared-alike", "-o", tmp_path / "m.json")
    assert learned.returncode == 0, learned.stderr
    assert "the kinds weighted by how alike they are" in learned.stdout
    saved = json.loads((tmp_path / "m.json").read_text())
    w = saved["similarity"]
    assert saved["prior"] == "shared" and len(w) == 3 and all(len(r) == 3 for r in w)
    assert all(w[i][i] == 1 for i in range(3)) and all(0 < w[i][j] <= 1 for i in range(3)
                                                       for j in range(3) if i != j)
    assert all(max(w[i][j] for j in range(3) if j != i) == 1 for i in range(3))
    shown = likeme("evaluate", tmp_path / "m.json", "--json")
    assert shown.returncode == 0, shown.stderr
    new = likeme("explore", *ROBOT, "--budget", "40", "--belief", "shared-alike", "--log",
                 tmp_path / "d.jsonl", "--quiet")
    assert new.returncode == 0, new.stderr
    _one_line_error(likeme("explore", *ROBOT, "--budget", "40", "--belief", "alike", "--log",
                           tmp_path / "e.jsonl", "--quiet"), "or shared-alike, got 'alike'")


def test_shared_tilt_is_learned_recorded_decided_and_explored_with(tmp_path):
    log = tmp_path / "explore.jsonl"
    assert likeme("explore", *ROBOT, "--kinds", "pear", "lemon", "--trials", "2", "--log",
                  log, "--quiet").returncode == 0
    new = likeme("explore", *ROBOT, "--kinds", "chicken", "--budget", "12", "--belief",
                 "shared-tilt", "--log", log, "--quiet")
    assert new.returncode == 0, new.stderr
    learned = likeme("learn", log, "--prior", "shared-tilt", "-o", tmp_path / "m.json")
    assert learned.returncode == 0, learned.stderr
    assert "prior shared-tilt (strength" in learned.stdout and "tilt in logits" in learned.stdout
    saved = json.loads((tmp_path / "m.json").read_text())
    assert saved["prior"] == "shared-tilt" and saved["version"] == 2
    shown = likeme("evaluate", tmp_path / "m.json", "--json")
    assert shown.returncode == 0, shown.stderr
    assert likeme("learn", log, "-o", tmp_path / "m0.json").returncode == 0
    again = likeme("evaluate", tmp_path / "m0.json", "--prior", "shared-tilt", "--json")
    assert again.returncode == 0 and again.stdout == shown.stdout, again.stderr
