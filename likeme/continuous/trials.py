"""The continuous part of an exploration log: positions and action parameters, checked.

A trial of a parameterised action (one whose ``[actions.NAME]`` declares ``ranges``)
carries, beside the discrete fields every trial has:

    "params":   {"x": 0.12, "y": -0.30}   the action's parameters, inside their ranges
    "start_xy": [x, y]   where the camera saw the object before the action [m, table frame]
    "end_xy":   [x, y]   where it saw it after, or null when it saw none (it left the view)
    "true_start_xy", "true_end_xy": the same from the robot's ground truth, when it has it

A trial's *mode* is how it ended: ``completed``; else the robot's reason (``dropped``,
``unstable`` ...); and ``left_table`` whenever the end is not seen on the table (the
continuous model has no position for it: only its probability). Every value is checked:
a bad position, a parameter outside its range or missing, NaN, or a log that has trials of
one action with and without positions is refused with one line naming file, line and value.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from likeme.base.errors import DataError
from likeme.core.learning.experience import DIVERGED, is_header, parse_record
from likeme.spec import DomainSpec
from likeme.spec.params import check_params

__all__ = ["ActionTrials", "read_trials", "COMPLETED", "LEFT_TABLE", "MAX_COORDINATE",
           "parameterised", "position", "CONTINUOUS_KEYS"]

#: The mode of a trial whose action ran to its end with the object seen on the table.
COMPLETED = "completed"
#: The mode of a trial whose object was not seen on the table afterwards.
LEFT_TABLE = "left_table"
#: A position farther than this from the table's centre is refused as bad data [m]: a
#: table-top camera does not see 20 m away; a unit mistake (mm for m) lands here.
MAX_COORDINATE = 20.0
#: The keys a continuous trial adds; one of them marks the trial as continuous.
CONTINUOUS_KEYS = ("params", "start_xy", "end_xy", "true_start_xy", "true_end_xy")


@dataclass(frozen=True)
class ActionTrials:
    """The trials of one (kind, action): start (N, 2) and end (N, 2) positions [m] (end
    NaN where not seen), params (N, P) in the action's range order, modes (N,), the
    discrete states and next states (N,), and the log lines they came from (N,)."""

    kind: str
    action: str
    start: np.ndarray
    params: np.ndarray
    end: np.ndarray
    modes: tuple[str, ...]
    states: tuple[str, ...]
    next_states: tuple[str, ...]
    lines: tuple[int, ...]


def parameterised(spec: DomainSpec) -> dict[str, Any]:
    """Name -> ActionSpec of the domain's parameterised actions, in domain order."""
    return {a: s for a, s in spec.actions.items() if s.ranges}


def _bad(where: str, key: str, value: Any, why: str) -> DataError:
    shown = json.dumps(value) if not isinstance(value, float) else repr(value)
    return DataError(f"{where}: {key} = {shown[:60]} {why}")


def position(where: str, key: str, value: Any) -> tuple[float, float]:
    ok = (isinstance(value, list) and len(value) == 2
          and all(isinstance(c, int | float) and not isinstance(c, bool) for c in value))
    if not ok:
        raise _bad(where, key, value, "is not a position [x, y] in metres")
    if not all(math.isfinite(c) for c in value):
        raise _bad(where, key, value, "is not finite")
    if math.hypot(*value) > MAX_COORDINATE:
        raise _bad(where, key, value, f"is more than {MAX_COORDINATE:g} m from the table's "
                   "centre (metres expected)")
    return float(value[0]), float(value[1])


def _trial(rec: dict[str, Any], where: str, spec: DomainSpec, table: Any) -> tuple:
    action = str(rec.get("action"))
    ranges = spec.actions[action].ranges if action in spec.actions else {}
    params = check_params(where, str(action), ranges, rec.get("params"))
    start = position(where, "start_xy", rec.get("start_xy"))
    end_raw = rec.get("end_xy")
    end = (math.nan, math.nan) if end_raw is None else position(where, "end_xy", end_raw)
    for key in ("true_start_xy", "true_end_xy"):
        if rec.get(key) is not None:
            position(where, key, rec[key])
    seen = end_raw is not None and bool(table.contains(np.asarray(end)))
    if not seen:
        mode = LEFT_TABLE
    elif rec.get("completed", True):
        mode = COMPLETED
    else:
        mode = str(rec.get("reason"))
    return start, params, end, mode


def read_trials(path: str | Path, spec: DomainSpec) -> dict[tuple[str, str], ActionTrials]:
    """(kind, action) -> ActionTrials of the log's parameterised trials (none: {})."""
    path = Path(path)
    rows: dict[tuple[str, str], list[tuple]] = {}
    plain: dict[str, int] = {}
    actions = parameterised(spec)
    with path.open("rb") as fh:
        for n, line in enumerate(fh, start=1):
            if not line.strip():
                continue
            where = f"{path}:{n}"
            rec = parse_record(line, where, ())
            if is_header(rec):
                continue
            action = rec.get("action")
            marked = any(k in rec for k in CONTINUOUS_KEYS)
            if marked and action not in actions:
                raise _bad(where, "action", action, "has no declared ranges, so no params or "
                           f"positions (parameterised: {', '.join(actions) or 'none'})")
            if not marked:
                plain.setdefault(str(action), n)
                continue
            if rec.get("reason") == DIVERGED:   # no outcome, as the count model skips it
                continue
            t = _trial(rec, where, spec, spec.geometry)
            rows.setdefault((str(rec["kind"]), str(action)), []).append(
                (*t, str(rec["state"]), str(rec["next_state"]), n))
    for (_, action), items in rows.items():
        if action in plain:
            raise DataError(f"{path}:{plain[action]}: action = {json.dumps(action)} has no "
                            f"positions here but has them on line {items[0][-1]}: a log "
                            "mixes discrete-only and continuous trials of one action")
    return {key: _gather(key, items) for key, items in rows.items()}


def _gather(key: tuple[str, str], items: list[tuple]) -> ActionTrials:
    start, params, end, modes, states, nexts, lines = zip(*items, strict=True)
    return ActionTrials(key[0], key[1], np.array(start, dtype=float),
                        np.array(params, dtype=float).reshape(len(items), -1),
                        np.array(end, dtype=float), tuple(modes), tuple(states),
                        tuple(nexts), tuple(lines))
