"""The executions cache: reused across runs, torn last line cut off, bad lines refused."""

from __future__ import annotations

import pytest

from likeme.base.errors import DataError
from likeme.experiments.cache import RunCache


def test_values_survive_a_reopen(tmp_path):
    path = tmp_path / "runs.jsonl"
    with RunCache(path) as cache:
        cache.put(("robot", "pear", "left", "push_right", 0, 12), {"true_state": "right"})
        cache.put(("human", "pear", "left", "right", 0, 13), {"true_state": None})
    with RunCache(path) as cache:
        assert len(cache) == 2
        assert cache.get(("robot", "pear", "left", "push_right", 0, 12)) == {
            "true_state": "right"}
        assert ("robot", "pear", "left", "push_right", 1, 12) not in cache


def test_torn_last_line_is_cut_off(tmp_path):
    path = tmp_path / "runs.jsonl"
    with RunCache(path) as cache:
        cache.put(("a", 1), {"x": 1})
    good = path.read_bytes()
    path.write_bytes(good + b'{"key": ["a", 2], "val')
    with RunCache(path) as cache:
        assert len(cache) == 1
        cache.put(("a", 2), {"x": 2})
    assert path.read_bytes().startswith(good) and path.read_bytes().count(b"\n") == 2
    with RunCache(path) as cache:
        assert cache.get(("a", 2)) == {"x": 2}


def test_bad_line_in_the_middle_is_an_error(tmp_path):
    path = tmp_path / "runs.jsonl"
    path.write_text('{"key": ["a"], "value": 1}\nnonsense\n{"key": ["b"], "value": 2}\n')
    with pytest.raises(DataError, match=r"runs\.jsonl:2:"):
        RunCache(path)


def test_a_file_that_is_no_cache_is_refused_untouched(tmp_path):
    path = tmp_path / "model.json"
    path.write_bytes(b'{"format": "likeme-model"}')
    with pytest.raises(DataError, match=r"model\.json: its first line is no run cache line"):
        RunCache(path)
    assert path.read_bytes() == b'{"format": "likeme-model"}'


def test_a_whole_last_cache_line_without_newline_is_kept(tmp_path):
    path = tmp_path / "runs.jsonl"
    with RunCache(path) as cache:
        cache.put(("a", 1), {"v": 1})
    path.write_bytes(path.read_bytes()[:-1])
    with RunCache(path) as cache:
        assert cache.get(("a", 1)) == {"v": 1}
    assert path.read_bytes().endswith(b"}\n")
