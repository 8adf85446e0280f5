"""Experience data: the robot's trials as JSON Lines logs or as a counts CSV table.

A log line is ``{"kind", "state", "action", "next_state"}`` (extra keys allowed). A counts
table has the header ``kind,state,action,next_state,count`` (extra columns allowed; a
UTF-8 byte-order mark is allowed). Both are read as a stream: memory is bounded by the
number of distinct (kind, state, action, next state) rows, not by the file's length.
Every count and every sum of counts is at most MAX_COUNT, so sums are exact. Every
problem raises one line naming the file and line number.
"""

from __future__ import annotations

import csv
import re
from collections import Counter
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from likeme.base.errors import DataError, os_error_text
from likeme.base.files import load_json, open_regular
from likeme.base.seeds import trial_seed
from likeme.core.domain import Domain

__all__ = ["Experience", "read_experiences", "iter_experiences", "read_counts",
           "count_experiences", "count_log", "check_count", "FIELDS", "parse_record",
           "MAX_COUNT", "MAX_LINE_BYTES", "LOG_FORMAT", "read_log_header", "is_header",
           "TRIAL_SEED_TAG", "check_trial_seed", "DIVERGED"]

FIELDS = ("kind", "state", "action", "next_state")
#: ``format`` of a log's header line: ``{"format", "domain": <Domain dict>, "source",
#: "spec": <the robot's full domain file as a dict>}``, the domain it was explored in.
LOG_FORMAT = "likeme-exploration-log"

#: A trial's ``reason`` when the simulation diverged (the robot protocol's "unstable"):
#: what the physics did then says nothing about the action, so it never counts.
DIVERGED = "unstable"

#: What a header's ``seed`` (the run's base --seed) fixes: each record's ``seed`` must be
#: ``trial_seed(seed, TRIAL_SEED_TAG, kind, state, action, trial)``.
TRIAL_SEED_TAG = "explore"

#: Largest count of one cell, and of all cells together [trials]: 2**53, so that every
#: count, row total and grand total is exact in int64 and in float64 alike.
MAX_COUNT = 2**53

#: Longest line of a log or counts table [bytes]: a trial is ~300 bytes, a log's header
#: (a whole domain file) can be a few MiB.
MAX_LINE_BYTES = 4 << 20
MAX_HEADER_BYTES = MAX_LINE_BYTES

_BOM = b"\xef\xbb\xbf"  # a UTF-8 byte-order mark, which some spreadsheets write
_INTEGER = re.compile(r"[+-]?[0-9]+")


class Experience(NamedTuple):
    """One trial: object ``kind`` in ``state``, the robot did ``action``, saw ``next_state``."""

    kind: str
    state: str
    action: str
    next_state: str


def _lines(path: Path) -> Iterator[tuple[int, bytes]]:
    """(line number, line) of a text file, read as a stream; lines over MAX_LINE_BYTES
    and OS failures are DataErrors naming the file (and line)."""
    with open_regular(path, what="file") as fh:
        number = 0
        try:
            while line := fh.readline(MAX_LINE_BYTES + 1):
                number += 1
                if len(line) > MAX_LINE_BYTES:
                    raise DataError(f"{path}:{number}: line longer than {MAX_LINE_BYTES} "
                                    "bytes")
                yield number, line
        except OSError as exc:
            raise DataError(f"cannot read: {os_error_text(exc, path)}") from None


def parse_record(line: str | bytes, where: str, required: Sequence[str] = FIELDS,
                 what: str = "a line") -> dict[str, Any]:
    """One JSON Lines line -> its object, which must hold the ``required`` keys.
    DataError naming ``where`` (``path:line``) otherwise."""
    obj = load_json(line, where=where)
    if not isinstance(obj, dict):
        raise DataError(f"{where}: expected a JSON object, got {type(obj).__name__}")
    return require_fields(obj, where, required, what)


def require_fields(obj: dict[str, Any], where: str, required: Sequence[str] = FIELDS,
            what: str = "a line") -> dict[str, Any]:
    """``obj`` if it holds the ``required`` keys, else DataError naming ``where``."""
    missing = [k for k in required if k not in obj]
    if missing:
        keys = "key" if len(missing) == 1 else "keys"
        raise DataError(f"{where}: missing {keys} {', '.join(map(repr, missing))}; "
                        f"{what} needs {', '.join(required)}")
    return obj


def is_header(record: dict[str, Any]) -> bool:
    """Whether a parsed log line is the log's header (see :data:`LOG_FORMAT`)."""
    return record.get("format") == LOG_FORMAT


def read_log_header(path: str | Path) -> dict[str, Any] | None:
    """The header of a JSON Lines log (its first line), or None if it has none."""
    path = Path(path)
    for _, line in _lines(path):
        if b'"format"' not in line:
            return None
        record = parse_record(line.removeprefix(_BOM), f"{path}:1", ())
        if not is_header(record):
            return None
        if not isinstance(record.get("domain"), dict):
            raise DataError(f"{path}:1: the log header has no 'domain' table")
        return record
    return None


def _index(domain: Domain, where: str, values: Iterable[tuple[str, object]]) -> tuple[int, ...]:
    axes = {"kind": "kind", "state": "state", "action": "action", "next_state": "state"}
    out = []
    for key, name in values:
        out.append(domain.index(axes[key], name, where=f"{where}: {key}"))  # type: ignore[arg-type]
    return tuple(out)


def check_trial_seed(record: dict[str, Any], base: int, where: str) -> None:
    """DataError naming ``where`` unless ``record`` carries the trial seed the run's base
    seed ``base`` gives its (kind, state, action, trial): a log is one experiment."""
    trial, seed = record.get("trial"), record.get("seed")
    if isinstance(trial, bool) or not isinstance(trial, int):
        raise DataError(f"{where}: 'trial' must be an integer, got {_short(trial)}")
    key = (record["kind"], record["state"], record["action"], trial)
    if seed != trial_seed(base, TRIAL_SEED_TAG, *key):
        raise DataError(f"{where}: trial {'/'.join(map(str, key))} has seed {_short(seed)}, "
                        f"not the one the log's header seed {base} gives it (records of "
                        "another run?); give each run its own log")


def _header_seed(header: dict[str, Any], where: str) -> int | None:
    base = header.get("seed")
    if base is None:
        return None
    if isinstance(base, bool) or not isinstance(base, int):
        raise DataError(f"{where}: the log header's 'seed' must be an integer, got "
                        f"{_short(base)}")
    return base


def _trials(path: Path, domain: Domain) -> Iterator[tuple[dict[str, Any], tuple[int, ...]]]:
    """(record, its (kind, state, action, next state) indices) per trial of a log; blank
    lines, the header and diverged trials (``reason`` DIVERGED: no outcome of the action)
    are skipped. When the header records the run's base ``seed``, every record must carry
    its trial seed (see check_trial_seed); O(1) memory a line."""
    base = None
    for n, line in _lines(path):
        if n == 1:
            line = line.removeprefix(_BOM)
        if not line.strip():
            continue
        where = f"{path}:{n}"
        obj = parse_record(line, where, ())
        if n == 1 and is_header(obj):
            base = _header_seed(obj, where)
            continue
        require_fields(obj, where)
        index = _index(domain, where, ((k, obj[k]) for k in FIELDS))
        if base is not None:
            check_trial_seed(obj, base, where)
        if obj.get("reason") != DIVERGED:
            yield obj, index


def iter_experiences(path: str | Path, domain: Domain) -> Iterator[Experience]:
    """The trials of a JSON Lines log, one at a time; blank lines and the header are
    skipped. DataError/UnknownNameError name ``path:line``."""
    for obj, _ in _trials(Path(path), domain):
        yield Experience(*(obj[k] for k in FIELDS))


def read_experiences(path: str | Path, domain: Domain) -> list[Experience]:
    """Every trial of a JSON Lines log (see iter_experiences)."""
    return list(iter_experiences(path, domain))


def count_log(path: str | Path, domain: Domain) -> np.ndarray:
    """Counts ``(n_kinds, n_states, n_actions, n_states)`` int64 of a JSON Lines log,
    aggregated while reading (memory: one entry per distinct row)."""
    rows: Counter[tuple[int, ...]] = Counter()
    for _, idx in _trials(Path(path), domain):
        rows[idx] += 1
    return _to_array(rows, domain)


def _to_array(rows: Counter[tuple[int, ...]], domain: Domain) -> np.ndarray:
    counts = np.zeros(domain.shape, dtype=np.int64)
    for idx, c in rows.items():
        counts[idx] = c
    return counts


def count_experiences(experiences: Iterable[Experience], domain: Domain) -> np.ndarray:
    """Counts array ``(n_kinds, n_states, n_actions, n_states)`` int64 of the trials."""
    rows: Counter[tuple[int, ...]] = Counter()
    for i, e in enumerate(experiences):
        rows[_index(domain, f"experience {i}", zip(FIELDS, e, strict=True))] += 1
    return _to_array(rows, domain)


def check_count(value: object, where: str) -> int:
    """``value`` as an int in [0, MAX_COUNT], or DataError naming ``where`` and the value."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
        raise DataError(f"{where}: count must be a non-negative integer, got {_short(value)}")
    if value > MAX_COUNT:
        raise DataError(f"{where}: count {_short(value)} is more than the maximum "
                        f"{MAX_COUNT} (2**53)")
    return int(value)


def _short(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 40 else f"{text[:20]}...({len(text)} characters)"


def _parse_count(text: str | None, where: str) -> int:
    raw = (text or "").strip()
    if not _INTEGER.fullmatch(raw):
        raise DataError(f"{where}: count must be a non-negative integer, got {_short(text)}")
    if len(raw.lstrip("+-").lstrip("0")) > len(str(MAX_COUNT)):  # int() of it would be slow
        sign = "negative " if raw.startswith("-") else ""
        raise DataError(f"{where}: {sign}count {_short(raw)} is out of range [0, {MAX_COUNT}]")
    return check_count(int(raw), where)


def _csv_lines(path: Path, text: str | None) -> Iterator[str]:
    if text is not None:
        yield from text.removeprefix("\ufeff").splitlines(keepends=True)
        return
    for n, line in _lines(path):
        try:
            yield (line.removeprefix(_BOM) if n == 1 else line).decode("utf-8")
        except UnicodeDecodeError:
            raise DataError(f"{path}:{n}: not UTF-8 text") from None


def read_counts(path: str | Path, domain: Domain, *, text: str | None = None) -> np.ndarray:
    """Read a counts CSV (rows for the same cell add up) into ``(n_kinds, n_states,
    n_actions, n_states)`` int64. ``text`` gives the content directly (``path`` names it)."""
    path = Path(path)
    reader = csv.DictReader(_csv_lines(path, text))
    try:
        return _read_rows(reader, path, domain)
    except csv.Error as exc:
        raise DataError(f"{path}:{reader.line_num}: not a valid CSV line ({exc})") from None


def _read_rows(reader: csv.DictReader[str], path: Path, domain: Domain) -> np.ndarray:
    header = reader.fieldnames or []
    if not header:
        raise DataError(f"{path}: empty file; expected header {','.join((*FIELDS, 'count'))}")
    header = [h.strip() for h in header]
    reader.fieldnames = header
    for col in (*FIELDS, "count"):
        if col not in header:
            raise DataError(f"{path}:1: missing column {col!r}; header must have "
                            + ",".join((*FIELDS, "count")))
    rows: Counter[tuple[int, ...]] = Counter()
    total = 0
    for row in reader:
        where = f"{path}:{reader.line_num}"
        if None in row:
            raise DataError(f"{where}: more fields than the header has")
        idx = _index(domain, where, [(k, (row[k] or "").strip()) for k in FIELDS])
        value = _parse_count(row["count"], where)
        rows[idx] += value
        total += value
        if rows[idx] > MAX_COUNT or total > MAX_COUNT:
            raise DataError(f"{where}: counts add up to more than the maximum {MAX_COUNT} "
                            "(2**53)")
    return _to_array(rows, domain)
