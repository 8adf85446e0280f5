"""The exploration log and seeds, without a robot: torn lines, bad lines, stable seeds."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from likeme.base.errors import DataError
from likeme.base.seeds import trial_seed
from likeme.loops.explore.log import LogWriter, read_log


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


@pytest.mark.parametrize("tail", [b'{"kind": "pe', b'{"kind": "pear"', b"{", b"  "])
def test_unterminated_last_line_is_torn_cut_and_redone(tmp_path, tail):
    log = tmp_path / "log.jsonl"
    _write(log, 2)
    good = log.stat().st_size
    with open(log, "ab") as f:
        f.write(tail)
    contents = read_log(log)
    assert len(contents.records) == 2 and contents.good_bytes == good
    assert contents.torn_line == 3
    with LogWriter(log) as w:
        assert w.contents.torn_line == 3 and log.stat().st_size == good
        w.write(_record(2))
    assert [r["trial"] for r in read_log(log).records] == [0, 1, 2]


@pytest.mark.parametrize("tail", [b"garbage\n", b'{"kind": "pear"}\n', b"[1, 2]\n"])
def test_complete_invalid_last_line_is_an_error_not_torn(tmp_path, tail):
    log = tmp_path / "log.jsonl"
    _write(log, 2)
    with open(log, "ab") as f:
        f.write(tail)
    before = log.read_bytes()
    with pytest.raises(DataError, match=r"log\.jsonl:3:"):
        read_log(log)
    with pytest.raises(DataError, match=r"log\.jsonl:3:"):
        LogWriter(log)
    assert log.read_bytes() == before  # nothing deleted


def test_bad_line_in_the_middle_names_its_line(tmp_path):
    log = tmp_path / "log.jsonl"
    _write(log, 1)
    with open(log, "ab") as f:
        f.write(b"not json\n")
        f.write((json.dumps(_record(1)) + "\n").encode())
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


@pytest.mark.slow
def test_trial_seed_is_stable_across_processes():
    here = trial_seed(3, "explore", "pear", "left", "push_right", 4)
    code = ("from likeme.base.seeds import trial_seed;"
            "print(trial_seed(3, 'explore', 'pear', 'left', 'push_right', 4))")
    env = dict(os.environ, PYTHONHASHSEED="12345")
    there = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                           text=True, check=True).stdout.strip()
    assert int(there) == here
    assert 0 <= here < 2**63
    others = {trial_seed(3, "explore", "pear", "left", "push_right", t) for t in range(100)}
    assert len(others) == 100 and here in others
    assert trial_seed(4, "explore", "pear", "left", "push_right", 4) != here


def _header(seed: int) -> str:
    """The header line explore writes for the paper's domain and ``seed``."""
    from likeme.loops.explore.setting import domain_of, log_header

    return json.dumps(log_header(domain_of(lambda: None), seed=seed)) + "\n"


def _explore_record(seed: int, kind: str, state: str, action: str, trial: int) -> dict:
    rec = _record(trial)
    rec.update(kind=kind, state=state, action=action,
               seed=trial_seed(seed, "explore", kind, state, action, trial))
    return rec


@pytest.mark.parametrize("where", [0, 1, 2])
def test_a_log_is_one_experiment_wherever_the_other_seed_is(tmp_path, where):
    from likeme.loops.explore import ExploreSettings, explore

    log = tmp_path / "log.jsonl"
    keys = [("pear", "left", "push_right", t) for t in range(3)]
    lines = [_explore_record(5 if i == where else 0, *k) for i, k in enumerate(keys)]
    log.write_text(_header(0) + "".join(json.dumps(r) + "\n" for r in lines))
    before = log.read_bytes()
    with pytest.raises(DataError, match=rf"log\.jsonl:{where + 2}: trial pear/left/push_right/"
                                        rf"{where} was recorded with another --seed"):
        explore(lambda: None, settings=ExploreSettings(
            log=log, kinds=["pear"], states=["left"], actions=["push_left"], trials=1, seed=0))
    assert log.read_bytes() == before


def test_a_trial_twice_in_a_log_is_refused(tmp_path):
    from likeme.loops.explore import ExploreSettings, explore

    log = tmp_path / "log.jsonl"
    rec = _explore_record(0, "pear", "left", "push_right", 0)
    log.write_text(_header(0) + json.dumps(rec) + "\n" + json.dumps(_explore_record(
        0, "pear", "left", "push_left", 0)) + "\n" + json.dumps(rec) + "\n")
    with pytest.raises(DataError, match=r"log\.jsonl:4: trial pear/left/push_right/0 is "
                                        r"already on line 2"):
        explore(lambda: None, settings=ExploreSettings(log=log, trials=1, seed=0))
