"""learn refuses a log whose records disagree with its header's base seed (a log is one
experiment), wherever the disagreeing record is; headerless logs are counted as they are."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from likeme.base.errors import DataError
from likeme.base.seeds import trial_seed
from likeme.core import Domain, learn
from likeme.core.learning.experience import LOG_FORMAT, TRIAL_SEED_TAG

KEYS = [("pear", "left", "push_right", t) for t in range(4)]


def _record(base: int, key: tuple) -> dict:
    kind, state, action, trial = key
    return {"kind": kind, "state": state, "action": action, "next_state": "right",
            "trial": trial, "seed": trial_seed(base, TRIAL_SEED_TAG, *key)}


def _write(path, records, *, seed: int | None = 0) -> None:
    lines = []
    if seed is not None:
        lines.append({"format": LOG_FORMAT, "source": "test", "seed": seed,
                      "domain": Domain.default().to_dict()})
    lines += records
    path.write_text("".join(json.dumps(r) + "\n" for r in lines))


def test_a_log_of_one_experiment_is_learned(tmp_path):
    log = tmp_path / "log.jsonl"
    _write(log, [_record(7, k) for k in KEYS], seed=7)
    assert int(learn(log).counts.sum()) == len(KEYS)


@settings(max_examples=25, deadline=None)
@given(where=st.integers(0, len(KEYS) - 1), other=st.integers(1, 2**31))
def test_another_seed_is_refused_wherever_it_is(tmp_path_factory, where, other):
    log = tmp_path_factory.mktemp("log") / "log.jsonl"
    records = [_record(other if i == where else 0, k) for i, k in enumerate(KEYS)]
    _write(log, records, seed=0)
    bad = records[where]["seed"]
    with pytest.raises(DataError, match=rf"log\.jsonl:{where + 2}: trial pear/left/"
                                        rf"push_right/{where} has seed {bad}, not the one"):
        learn(log)


def test_a_record_without_an_integer_trial_is_refused(tmp_path):
    log = tmp_path / "log.jsonl"
    rec = _record(0, KEYS[0]) | {"trial": "0"}
    _write(log, [rec])
    with pytest.raises(DataError, match=r"log\.jsonl:2: 'trial' must be an integer"):
        learn(log)


def test_a_bad_header_seed_is_refused(tmp_path):
    log = tmp_path / "log.jsonl"
    _write(log, [_record(0, KEYS[0])], seed=None)
    header = {"format": LOG_FORMAT, "seed": "zero", "domain": Domain.default().to_dict()}
    log.write_text(json.dumps(header) + "\n" + log.read_text())
    with pytest.raises(DataError, match=r"log\.jsonl:1: the log header's 'seed' must be"):
        learn(log)


def test_a_headerless_log_is_counted_as_it_is(tmp_path):
    """No header, no base seed to check against: every record counts (documented)."""
    log = tmp_path / "log.jsonl"
    _write(log, [_record(i, k) for i, k in enumerate(KEYS)], seed=None)
    assert int(learn(log).counts.sum()) == len(KEYS)


def test_cli_learn_names_file_line_and_value(tmp_path):
    log = tmp_path / "log.jsonl"
    records = [_record(0, k) for k in KEYS]
    records[2]["seed"] = 12345
    _write(log, records, seed=0)
    done = subprocess.run([sys.executable, "-m", "likeme.cli", "learn", str(log), "-o",
                           str(tmp_path / "m.json")], capture_output=True, text=True)
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "log.jsonl:4:" in lines[0] and "12345" in lines[0]
    assert not (tmp_path / "m.json").exists()
