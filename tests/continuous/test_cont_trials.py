"""Continuous trials in a log: read back, and every bad value refused in one line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from likeme.base.errors import DataError
from likeme.continuous.trials import COMPLETED, LEFT_TABLE, read_trials

GOOD = {"kind": "pear", "state": "left", "action": "place_at", "next_state": "right",
        "completed": True, "reason": None, "params": {"x": 0.1, "y": -0.2},
        "start_xy": [0.1, 0.2], "end_xy": [0.1, -0.2]}


def _log(tmp_path: Path, *records: dict | str) -> Path:
    path = tmp_path / "log.jsonl"
    path.write_text("".join((r if isinstance(r, str) else json.dumps(r)) + "\n"
                            for r in records))
    return path


def test_reads_positions_params_and_modes(tmp_path: Path, spec) -> None:
    off = {**GOOD, "end_xy": None, "next_state": "off_table"}
    dropped = {**GOOD, "completed": False, "reason": "dropped", "end_xy": [0.1, 0.0]}
    trials = read_trials(_log(tmp_path, GOOD, off, dropped), spec)
    t = trials[("pear", "place_at")]
    assert t.modes == (COMPLETED, LEFT_TABLE, "dropped")
    assert t.params.tolist() == [[0.1, -0.2]] * 3
    assert t.lines == (1, 2, 3)


def test_a_log_without_positions_has_no_continuous_trials(tmp_path: Path, spec) -> None:
    plain = {"kind": "pear", "state": "left", "action": "push_right", "next_state": "right"}
    assert read_trials(_log(tmp_path, plain), spec) == {}


@pytest.mark.parametrize(("change", "says"), [
    ({"start_xy": [0.1, "a"]}, "start_xy = [0.1, \"a\"] is not a position"),
    ({"end_xy": [0.1]}, "end_xy = [0.1] is not a position"),
    ({"start_xy": [1500.0, 0.0]}, "more than 20 m"),
    ({"params": {"x": 0.1, "y": 0.9}}, "params.y = 0.9 is outside place_at's range [-0.45, 0.45]"),
    ({"params": {"x": 0.1}}, "must give exactly x, y for place_at"),
    ({"params": {"x": True, "y": 0.0}}, "params.x = True is not a finite number"),
])
def test_bad_values_name_file_line_and_value(tmp_path: Path, spec, change, says) -> None:
    path = _log(tmp_path, GOOD, {**GOOD, **change})
    with pytest.raises(DataError) as err:
        read_trials(path, spec)
    msg = str(err.value)
    assert msg.startswith(f"{path}:2: ") and says in msg and "\n" not in msg


def test_nan_is_refused(tmp_path: Path, spec) -> None:
    path = _log(tmp_path, json.dumps(GOOD).replace("[0.1, 0.2]", "[NaN, 0.2]"))
    with pytest.raises(DataError, match=r"log.jsonl:1: start_xy = \[NaN, 0.2\] is not finite"):
        read_trials(path, spec)


def test_params_on_a_discrete_action_are_refused(tmp_path: Path, spec) -> None:
    path = _log(tmp_path, {**GOOD, "action": "place_left"})
    with pytest.raises(DataError, match="log.jsonl:1: action = \"place_left\" has no declared "
                       "ranges.*parameterised: place_at, push_along"):
        read_trials(path, spec)


def test_a_log_mixing_discrete_only_and_continuous_trials_of_one_action(tmp_path, spec):
    bare = {k: GOOD[k] for k in ("kind", "state", "action", "next_state")}
    path = _log(tmp_path, GOOD, bare)
    with pytest.raises(DataError, match=r"log.jsonl:2: action = \"place_at\" has no positions "
                       r"here but has them on line 1"):
        read_trials(path, spec)


def test_a_torn_line_is_named(tmp_path: Path, spec) -> None:
    path = _log(tmp_path, GOOD, '{"kind": "pear", "sta')
    with pytest.raises(DataError, match=r"log.jsonl:2: "):
        read_trials(path, spec)
