"""Experience data: the robot's trials as JSON Lines logs or as a counts CSV table.

A log line is ``{"kind", "state", "action", "next_state"}`` (extra keys allowed). A counts
table has the header ``kind,state,action,next_state,count`` (extra columns allowed).
Every problem raises one line naming the file and line number.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from likeme.core.domain import Domain
from likeme.core.errors import DataError

__all__ = ["Experience", "read_experiences", "read_counts", "count_experiences", "FIELDS",
           "parse_record", "LOG_FORMAT", "read_log_header", "is_header"]

FIELDS = ("kind", "state", "action", "next_state")
#: ``format`` of a log's header line: ``{"format", "domain": <Domain dict>, "source",
#: "spec": <the robot's full domain file as a dict>}``, the domain it was explored in.
LOG_FORMAT = "likeme-exploration-log"
MAX_HEADER_BYTES = 4 << 20  # [bytes] a header (a domain file) longer than this is refused


class Experience(NamedTuple):
    """One trial: object ``kind`` in ``state``, the robot did ``action``, saw ``next_state``."""

    kind: str
    state: str
    action: str
    next_state: str


def _open(path: Path) -> list[str]:
    try:
        return path.read_text(encoding="utf-8").splitlines()
    except FileNotFoundError:
        raise DataError(f"{path}: no such file") from None
    except UnicodeDecodeError:
        raise DataError(f"{path}: not a UTF-8 text file") from None
    except OSError as exc:
        raise DataError(f"{path}: cannot read ({exc.strerror})") from None


def parse_record(line: str | bytes, where: str, required: Sequence[str] = FIELDS,
                 what: str = "a line") -> dict[str, Any]:
    """One JSON Lines line -> its object, which must hold the ``required`` keys.
    DataError naming ``where`` (``path:line``) otherwise."""
    try:
        obj = json.loads(line)
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        detail = exc.msg if isinstance(exc, json.JSONDecodeError) else "not UTF-8"
        raise DataError(f"{where}: not valid JSON ({detail})") from None
    if not isinstance(obj, dict):
        raise DataError(f"{where}: expected a JSON object, got {type(obj).__name__}")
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
    try:
        with open(path, "rb") as f:
            line = f.readline(MAX_HEADER_BYTES + 1)
    except OSError as exc:
        raise DataError(f"{path}: cannot read ({exc.strerror})") from None
    if len(line) > MAX_HEADER_BYTES:
        raise DataError(f"{path}:1: first line longer than {MAX_HEADER_BYTES} bytes")
    if b'"format"' not in line:
        return None
    record = parse_record(line, f"{path}:1", ())
    if not is_header(record):
        return None
    if not isinstance(record.get("domain"), dict):
        raise DataError(f"{path}:1: the log header has no 'domain' table")
    return record


def _index(domain: Domain, where: str, values: Iterable[tuple[str, object]]) -> tuple[int, ...]:
    axes = {"kind": "kind", "state": "state", "action": "action", "next_state": "state"}
    out = []
    for key, name in values:
        out.append(domain.index(axes[key], name, where=f"{where}: {key}"))  # type: ignore[arg-type]
    return tuple(out)


def read_experiences(path: str | Path, domain: Domain) -> list[Experience]:
    """Read a JSON Lines log; blank lines are skipped. DataError/UnknownNameError name
    ``path:line``."""
    path = Path(path)
    out = []
    for n, line in enumerate(_open(path), start=1):
        if not line.strip():
            continue
        where = f"{path}:{n}"
        obj = parse_record(line, where, ())
        if is_header(obj):
            continue
        obj = parse_record(line, where)
        _index(domain, where, ((k, obj[k]) for k in FIELDS))
        out.append(Experience(*(obj[k] for k in FIELDS)))
    return out


def count_experiences(experiences: Iterable[Experience], domain: Domain) -> np.ndarray:
    """Counts array ``(n_kinds, n_states, n_actions, n_states)`` int64 of the trials."""
    counts = np.zeros(domain.shape, dtype=np.int64)
    for i, e in enumerate(experiences):
        idx = _index(domain, f"experience {i}", zip(FIELDS, e, strict=True))
        counts[idx] += 1
    return counts


def _parse_count(text: str | None, where: str) -> int:
    try:
        value = int((text or "").strip())
    except ValueError:
        raise DataError(f"{where}: count must be a non-negative integer, got {text!r}") from None
    if value < 0:
        raise DataError(f"{where}: count must be a non-negative integer, got {value}")
    return value


def read_counts(path: str | Path, domain: Domain, *, text: str | None = None) -> np.ndarray:
    """Read a counts CSV (rows for the same cell add up) into ``(n_kinds, n_states,
    n_actions, n_states)`` int64. ``text`` gives the content directly (``path`` names it)."""
    path = Path(path)
    lines = _open(path) if text is None else text.splitlines()
    reader = csv.DictReader(lines)
    header = reader.fieldnames or []
    if not header:
        raise DataError(f"{path}: empty file; expected header {','.join((*FIELDS, 'count'))}")
    header = [h.strip() for h in header]
    reader.fieldnames = header
    for col in (*FIELDS, "count"):
        if col not in header:
            raise DataError(f"{path}:1: missing column {col!r}; header must have "
                            + ",".join((*FIELDS, "count")))
    counts = np.zeros(domain.shape, dtype=np.int64)
    for row in reader:
        where = f"{path}:{reader.line_num}"
        if None in row:
            raise DataError(f"{where}: more fields than the header has")
        values = [(k, (row[k] or "").strip()) for k in FIELDS]
        idx = _index(domain, where, values)
        counts[idx] += _parse_count(row["count"], where)
    return counts
