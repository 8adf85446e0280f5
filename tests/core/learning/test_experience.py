"""Experience logs (JSON Lines) and counts tables (CSV), and their line-numbered errors."""

from __future__ import annotations

import numpy as np
import pytest

from likeme.core import (
    DataError,
    Domain,
    Experience,
    TransitionModel,
    UnknownNameError,
    read_counts,
    read_experiences,
)

DOM = Domain.default()
LINE = '{"kind": "pear", "state": "left", "action": "push_right", "next_state": "right"}'


def test_read_log_with_extra_keys_and_blank_lines(tmp_path):
    path = tmp_path / "log.jsonl"
    path.write_text(LINE + "\n\n" + LINE.replace("}", ', "seed": 3, "reason": "ok"}') + "\n")
    exps = read_experiences(path, DOM)
    assert exps == [Experience("pear", "left", "push_right", "right")] * 2
    tm = TransitionModel(domain=DOM).fit(exps)
    assert tm.counts_[0, 0, 4, 1] == 2 and tm.counts_.sum() == 2


@pytest.mark.parametrize("bad, match", [
    ('{"kind": "pear", "state": "left"', "log.jsonl:2: not valid JSON"),
    ('[1, 2]', "log.jsonl:2: expected a JSON object"),
    ('{"kind": "pear", "state": "left", "action": "push_right"}',
     "log.jsonl:2: missing key 'next_state'"),
    (LINE.replace('"pear"', '"apple"'), "log.jsonl:2: kind: unknown kind 'apple'; valid: pear"),
    (LINE.replace('"push_right"', '"jump"'), "log.jsonl:2: action: unknown action 'jump'"),
    (LINE.replace('"right"}', 'null}'), "log.jsonl:2: next_state: unknown state None"),
])
def test_bad_log_line_names_its_line(tmp_path, bad, match):
    path = tmp_path / "log.jsonl"
    path.write_text(LINE + "\n" + bad + "\n" + LINE + "\n")
    with pytest.raises((DataError, UnknownNameError), match=match):
        read_experiences(path, DOM)


def test_missing_log(tmp_path):
    with pytest.raises(DataError, match="no such file"):
        read_experiences(tmp_path / "none.jsonl", DOM)


def test_counts_csv_sums_duplicate_rows_and_allows_extra_columns(tmp_path):
    path = tmp_path / "c.csv"
    path.write_text("kind,state,action,next_state,count,note\n"
                    "lemon,right,place_left,left,3,a\nlemon,right,place_left,left,4,b\n"
                    "lemon, right ,place_left,off_table,1,\n")
    c = read_counts(path, DOM)
    assert c.dtype == np.int64 and c.shape == DOM.shape
    assert c[1, 1, 0, 0] == 7 and c[1, 1, 0, 2] == 1 and c.sum() == 8


@pytest.mark.parametrize("body, match", [
    ("kind,state,action,count\n", "c.csv:1: missing column 'next_state'"),
    ("kind,state,action,next_state,count\npear,left,push_left,left,-1\n",
     "c.csv:2: count must be a non-negative integer, got -1"),
    ("kind,state,action,next_state,count\npear,left,push_left,left,2.5\n",
     "c.csv:2: count must be a non-negative integer, got '2.5'"),
    ("kind,state,action,next_state,count\npear,left,push_left,left,1\npear,up,push_left,left,1\n",
     "c.csv:3: state: unknown state 'up'"),
    ("", "c.csv: empty file"),
])
def test_bad_counts_table(tmp_path, body, match):
    path = tmp_path / "c.csv"
    path.write_text(body)
    with pytest.raises((DataError, UnknownNameError), match=match):
        read_counts(path, DOM)


def test_counts_csv_and_log_with_a_byte_order_mark(tmp_path):
    d = Domain.default()
    table = tmp_path / "c.csv"
    table.write_bytes(b"\xef\xbb\xbfkind,state,action,next_state,count\n"
                      b"pear,left,push_left,left,4\n")
    assert read_counts(table, d).sum() == 4
    log = tmp_path / "l.jsonl"
    log.write_bytes(b'\xef\xbb\xbf{"kind": "pear", "state": "left", "action": "push_left", '
                    b'"next_state": "left"}\n')
    assert len(read_experiences(log, d)) == 1


def test_a_huge_line_is_refused_without_reading_it_whole(tmp_path):
    from likeme.core.learning.experience import MAX_LINE_BYTES

    log = tmp_path / "l.jsonl"
    log.write_bytes(b'{"kind": "' + b"p" * MAX_LINE_BYTES + b'"}\n')
    with pytest.raises(DataError, match=rf"l\.jsonl:1: line longer than {MAX_LINE_BYTES} bytes"):
        read_experiences(log, Domain.default())


def test_a_diverged_trial_never_counts(tmp_path):
    from likeme.core.learning.experience import count_log

    path = tmp_path / "log.jsonl"
    diverged = LINE.replace('"right"}', '"off_table", "completed": false, '
                                        '"reason": "unstable"}')
    path.write_text(LINE + "\n" + diverged + "\n" + LINE + "\n")
    assert read_experiences(path, DOM) == [Experience("pear", "left", "push_right", "right")] * 2
    counts = count_log(path, DOM)
    assert counts.sum() == 2 and counts[0, 0, 4, 1] == 2
