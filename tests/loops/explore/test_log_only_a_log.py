"""The exploration log is only ever a log: a file that is not one is refused untouched, a
complete last record that lost only its newline is kept, a torn tail is moved to LOG.torn
(never longer than a line may be, found with bounded reads) and redone by any run that
asks for its trial."""

from __future__ import annotations

import json
import tracemalloc
from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from likeme.base.appendlog import MAX_LOG_LINE_BYTES, torn_path
from likeme.base.errors import DataError
from likeme.loops.explore import ExploreSettings, explore
from likeme.loops.explore.log import LogWriter, read_log
from likeme.loops.explore.setting import domain_of, log_header
from likeme.testing import ScriptedRobot

HEADER = log_header(domain_of(ScriptedRobot), seed=0)
KEYS = ("pear", "left", "push_right")
_PEAK = 32 << 20  # [bytes] allocations allowed while refusing a 1 GiB file (a line is 4 MiB)


def _record(trial: int) -> dict:
    return {"kind": "pear", "state": "left", "action": "push_right", "next_state": "right",
            "true_state": "right", "completed": True, "reason": None, "seed": 7,
            "trial": trial, "sim_seconds": 1.0, "wall_seconds": 0.1}


def _log_bytes(n: int) -> bytes:
    lines = [HEADER, *(_record(t) for t in range(n))]
    return b"".join(json.dumps(x).encode() + b"\n" for x in lines)


@pytest.mark.parametrize("content", [
    b'{"format": "likeme-model", "counts": [[1, 2], [3, 4]]}',  # a model, no last newline
    b'{"format": "likeme-model"}\n{"kind": "pear"}\n',
    b"state,action\nleft,push\n",
    b"\x00" * 100,
    json.dumps(_record(0)).encode() + b"\n",  # records without the header explore writes
])
def test_a_file_that_is_not_a_log_is_refused_untouched(tmp_path, content):
    path = tmp_path / "model.json"
    path.write_bytes(content)
    with pytest.raises(DataError, match=r"model\.json: its first line is no exploration "
                                        r"log line; refused, the file is left untouched"):
        LogWriter(path, header=HEADER)
    with pytest.raises(DataError, match="left untouched"):
        explore(ScriptedRobot, settings=ExploreSettings(log=path, trials=1))
    assert path.read_bytes() == content and not torn_path(path).exists()


def test_a_huge_file_without_newlines_is_refused_with_bounded_memory(tmp_path):
    path = tmp_path / "big"
    with open(path, "wb") as fh:  # sparse: 1 GiB of zeros on no disk
        fh.truncate(1 << 30)
    tracemalloc.start()
    try:
        with pytest.raises(DataError, match="left untouched"):
            LogWriter(path, header=HEADER)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < _PEAK and path.stat().st_size == 1 << 30


def test_a_tail_longer_than_any_line_is_no_torn_line(tmp_path):
    path = tmp_path / "log.jsonl"
    path.write_bytes(_log_bytes(2))
    good = path.read_bytes()
    with open(path, "ab") as fh:
        fh.truncate(len(good) + MAX_LOG_LINE_BYTES + 10)
    with pytest.raises(DataError, match=r"last line has no newline and is longer than any "
                                        r"exploration log line"):
        LogWriter(path, header=HEADER)
    with pytest.raises(DataError, match="not a torn line"):
        read_log(path)
    assert path.stat().st_size == len(good) + MAX_LOG_LINE_BYTES + 10
    assert not torn_path(path).exists()


def test_a_complete_last_record_without_its_newline_is_kept(tmp_path):
    path = tmp_path / "log.jsonl"
    whole = _log_bytes(3)
    path.write_bytes(whole[:-1])
    assert [r["trial"] for r in read_log(path).records] == [0, 1, 2]
    with LogWriter(path, header=HEADER) as w:
        assert w.contents.torn_line == 0 and len(w.contents.records) == 3
    assert path.read_bytes() == whole and not torn_path(path).exists()


def test_a_complete_bad_last_line_without_newline_is_an_error(tmp_path):
    path = tmp_path / "log.jsonl"
    content = _log_bytes(1) + b'{"kind": "pear"}'
    path.write_bytes(content)
    with pytest.raises(DataError, match=r"log\.jsonl:3: missing keys"):
        LogWriter(path, header=HEADER)
    assert path.read_bytes() == content


def test_torn_tails_are_kept_beside_the_log(tmp_path):
    path = tmp_path / "log.jsonl"
    good = _log_bytes(2)
    for tail in (b'{"kind": "pe', b'{"kind": "pear", "sta'):
        with open(path, "wb") as fh:
            fh.write(good + tail)
        with LogWriter(path, header=HEADER) as w:
            assert w.contents.torn_line == 4
        assert path.read_bytes() == good
    assert torn_path(path).read_bytes() == b'{"kind": "pe\n{"kind": "pear", "sta\n'


def test_a_torn_header_is_cut_and_the_header_rewritten(tmp_path):
    path = tmp_path / "log.jsonl"
    header = json.dumps(HEADER).encode()
    path.write_bytes(header[:40])
    with LogWriter(path, header=HEADER) as w:
        assert w.contents.torn_line == 1
    assert path.read_bytes() == header + b"\n"
    assert torn_path(path).read_bytes() == header[:40] + b"\n"


@settings(max_examples=60, deadline=None)
@given(cut=st.integers(min_value=0, max_value=len(_log_bytes(3))))
def test_nothing_is_lost_wherever_a_write_stops(tmp_path_factory, cut):
    """Any prefix of a log is what a kill leaves: afterwards the log plus LOG.torn hold
    every byte of it, and the log holds every whole record in it."""
    path = tmp_path_factory.mktemp("cut") / "log.jsonl"
    prefix = _log_bytes(3)[:cut]
    path.write_bytes(prefix)
    with LogWriter(path, header=HEADER) as w:
        records = w.contents.records
    after = path.read_bytes()
    torn = torn_path(path).read_bytes() if torn_path(path).exists() else b""
    assert len(records) == sum(1 for line in prefix.split(b"\n")[1:] if line.endswith(b"}"))
    if torn:
        kept = after if b"\n" in prefix else b""  # a torn header is written afresh
        assert prefix == kept + torn[:-1]
    elif prefix:
        assert after in (prefix, prefix + b"\n")
    assert after.startswith(json.dumps(HEADER).encode() + b"\n")


def test_a_torn_trial_is_redone_by_a_later_run_that_asks_for_it(tmp_path):
    path = tmp_path / "log.jsonl"
    right = ExploreSettings(log=path, kinds=["pear"], states=["left"], actions=["push_right"],
                            trials=2)
    explore(ScriptedRobot, settings=right)
    full = read_log(path).records
    with open(path, "ab") as fh:  # a run of another action killed mid-line
        fh.write(b'{"kind": "pear", "state": "left", "action": "push_le')
    other = explore(ScriptedRobot, settings=right)
    assert other.torn_line == 4 and other.ran == 0
    assert torn_path(path).exists()
    asked = explore(ScriptedRobot, settings=replace(right, actions=("push_left",), trials=1))
    assert asked.ran == 1 and read_log(path).records[:2] == full
