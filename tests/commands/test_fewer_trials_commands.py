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
                    "aimed, shared or shared-alike, got 'share'")
