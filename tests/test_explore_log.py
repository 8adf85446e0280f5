"""The exploration log and seeds, without a robot: torn lines, bad lines, stable seeds."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from likeme.core.errors import DataError
from likeme.explore import trial_seed
from likeme.explore.log import LogWriter, read_log


def _record(trial: int) -> dict:
    return {"kind": "pear", "state": "left", "action": "push_right", "next_state": "right",
            "true_state": "right", "completed": True, "reason": None, "seed": 7,
            "trial": trial, "sim_seconds": 1.0, "wall_seconds": 0.1}


def _write(path, n):
    with LogWriter(path) as w:
        for t in range(n):
            w.write(_record(t))


def test_round_trip(tmp_path):
    log = tmp_path / "log.jsonl"
    _write(log, 3)
    contents = read_log(log)
    assert [r["trial"] for r in contents.records] == [0, 1, 2]
    assert contents.good_bytes == log.stat().st_size and contents.torn_line == 0
    assert list(json.loads(log.read_text().splitlines()[0]))[:4] == [
        "kind", "state", "action", "next_state"]


@pytest.mark.parametrize("tail", [b'{"kind": "pe', b'{"kind": "pear"}', b"garbage\n"])
def test_torn_last_line_is_cut_and_redone(tmp_path, tail):
    log = tmp_path / "log.jsonl"
    _write(log, 2)
    good = log.stat().st_size
    with open(log, "ab") as f:
        f.write(tail)
    contents = read_log(log)
    assert len(contents.records) == 2 and contents.good_bytes == good
    assert contents.torn_line == 3
    with LogWriter(log, good_bytes=contents.good_bytes) as w:
        w.write(_record(2))
    assert [r["trial"] for r in read_log(log).records] == [0, 1, 2]


def test_bad_line_in_the_middle_names_its_line(tmp_path):
    log = tmp_path / "log.jsonl"
    _write(log, 1)
    with open(log, "ab") as f:
        f.write(b"not json\n")
    with LogWriter(log) as w:
        w.write(_record(1))
    with pytest.raises(DataError, match=r"log\.jsonl:2:"):
        read_log(log)


def test_line_without_trial_is_an_error(tmp_path):
    log = tmp_path / "log.jsonl"
    log.write_text('{"kind": "pear", "state": "left", "action": "push_left", '
                   '"next_state": "left"}\n' + json.dumps(_record(0)) + "\n")
    with pytest.raises(DataError, match=r":1: missing keys 'trial', 'seed'"):
        read_log(log)


def test_missing_log_is_empty(tmp_path):
    assert read_log(tmp_path / "none.jsonl").records == []


def test_trial_seed_is_stable_across_processes():
    here = trial_seed(3, "explore", "pear", "left", "push_right", 4)
    code = ("from likeme.explore.seeds import trial_seed;"
            "print(trial_seed(3, 'explore', 'pear', 'left', 'push_right', 4))")
    env = dict(os.environ, PYTHONHASHSEED="12345")
    there = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                           text=True, check=True).stdout.strip()
    assert int(there) == here
    assert 0 <= here < 2**63
    others = {trial_seed(3, "explore", "pear", "left", "push_right", t) for t in range(100)}
    assert len(others) == 100 and here in others
    assert trial_seed(4, "explore", "pear", "left", "push_right", 4) != here
