"""The exploration log: JSON Lines, one trial a line, appended and flushed trial by trial.

Each line is an experience record (``kind``, ``state``, ``action``, ``next_state`` = the
final state *as perception saw it*) plus ``true_state`` (the robot's ground truth),
``completed``, ``reason``, ``seed``, ``trial``, ``sim_seconds`` and ``wall_seconds``.

The first line is a header naming the domain the log was explored in
(``core.experience.LOG_FORMAT``), so ``learn`` needs no ``--domain`` for it, and the run's
base ``seed``, which fixes every record's trial seed: ``learn`` and ``explore`` refuse a
record whose seed disagrees (a log is one experiment).

One process writes a log at a time: ``LogWriter`` holds an exclusive lock on it for the
whole run (a second writer is refused at once, naming the holder's pid) and reads the
log under that lock. It appends only to an exploration log: an empty or missing file, or
one whose first line is the header (a record, too, for a writer given no header) --
anything else is refused, untouched. Reading is strict: an unterminated last line that
is a whole JSON value is a complete line that lost only its newline (it is kept, the
newline added); any other unterminated last line is torn (what a killed writer leaves),
moved to ``LOG.torn`` and redone by any run that asks for its trial; any bad complete
line is a DataError naming its line number.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from likeme.base.appendlog import MAX_LOG_BYTES, AppendLog, check_ends, split_lines
from likeme.base.errors import DataError
from likeme.base.files import open_regular, read_bounded
from likeme.core.learning.experience import FIELDS as RECORD_FIELDS
from likeme.core.learning.experience import LOG_FORMAT, is_header, parse_record

__all__ = ["FIELDS", "LogContents", "read_log", "LogWriter", "trial_key"]

#: Keys of a log line, in the order they are written.
FIELDS = ("kind", "state", "action", "next_state", "true_state", "completed", "reason",
          "seed", "trial", "sim_seconds", "wall_seconds")
_REQUIRED = ("kind", "state", "action", "next_state", "trial", "seed")
#: How every header line starts (``format`` is its first key), and every record line.
_HEADER_START = json.dumps({"format": LOG_FORMAT})[:-1].encode("ascii")
_RECORD_START = json.dumps({"kind": ""})[:-3].encode("ascii")


@dataclass(frozen=True)
class LogContents:
    """What a log holds: its complete records (``lines``: the 1-based line number of
    each), the byte length they occupy, whether a torn (unterminated) last line
    followed them (``torn_line``, 1-based, or 0), and its header line (or None)."""

    records: list[dict[str, Any]]
    good_bytes: int
    torn_line: int
    lines: list[int] = field(default_factory=list)
    header: dict[str, Any] | None = None


def trial_key(record: dict[str, Any]) -> tuple[str, str, str, int]:
    """(kind, state, action, trial): what identifies a trial in a log."""
    return (record["kind"], record["state"], record["action"], int(record["trial"]))


def _parse(line: bytes, where: str) -> dict[str, Any]:
    record = parse_record(line, where, _REQUIRED, what="an exploration log line")
    if isinstance(record["trial"], bool) or not isinstance(record["trial"], int):
        raise DataError(f"{where}: 'trial' must be an integer, got {record['trial']!r}")
    for key in ("kind", "state", "action", "next_state"):
        if not isinstance(record[key], str):
            raise DataError(f"{where}: {key!r} must be a name (a string), got {record[key]!r}")
    return record


def _whole(line: bytes) -> Any:
    """The JSON value ``line`` holds, or None if it holds none (e.g. a torn line: no
    proper prefix of a JSON object is one)."""
    try:
        return json.loads(line)
    except ValueError:
        return None


def _recogniser(*, records: bool) -> Callable[[bytes, bool], bool]:
    """Whether a first line is an exploration log's: the header (or, with ``records``, a
    record), or a torn start of one when it is the file's only line."""
    starts = (_HEADER_START, _RECORD_START) if records else (_HEADER_START,)

    def recognise(line: bytes, terminated: bool) -> bool:
        obj = _whole(line)
        if isinstance(obj, dict):
            return is_header(obj) or (records and all(k in obj for k in RECORD_FIELDS))
        return not terminated and obj is None and any(
            line.startswith(s) or s.startswith(line) for s in starts)
    return recognise


def _contents(data: bytes, path: Path) -> LogContents:
    complete, tail = split_lines(data)
    if tail.strip() and _whole(tail) is not None:  # complete; only its newline is missing
        complete, tail = [*complete, tail], b""
    records, lines, header = [], [], None
    for number, line in enumerate(complete, start=1):
        if not line.strip():
            continue
        where = f"{path}:{number}"
        if number == 1 and is_header(first := parse_record(line, where, ())):
            header = first
            continue
        records.append(_parse(line, where))
        lines.append(number)
    torn = len(complete) + 1 if tail else 0
    return LogContents(records, len(data) - len(tail), torn, lines, header)


def read_log(path: str | Path, *, header: bool = False) -> LogContents:
    """Read an exploration log (without locking it); a missing file is an empty log. A file
    that is no exploration log (``header``: that does not start with the header) is a
    DataError naming it, found before it is read whole."""
    path = Path(path)
    if not path.exists() and not path.is_symlink():
        return LogContents([], 0, 0)
    with open_regular(path, what="exploration log") as fh:
        check_ends(fh.fileno(), path=path, what="exploration log", error=DataError,
                   recognise=_recogniser(records=not header))
    return _contents(read_bounded(path, limit=MAX_LOG_BYTES, what="exploration log"), path)


class LogWriter:
    """Hold a log for appending: locked until ``close()``, read under the lock
    (``contents``), a torn last line moved to ``LOG.torn``; each record is one line,
    synced to disk. A new (empty) log starts with ``header`` when one is given; with a
    ``header``, a non-empty log must start with one."""

    def __init__(self, path: str | Path, *, header: dict[str, Any] | None = None) -> None:
        self.path = Path(path)
        self._log = AppendLog(self.path, what="exploration log",
                              recognise=_recogniser(records=header is None))
        try:
            self.contents = _contents(self._log.data, self.path)
            if self.contents.torn_line:
                self._log.cut_torn()
            else:
                self._log.end_tail()
            if header is not None and not self._log.data:
                self._log.append(json.dumps(header).encode("utf-8"))
        except BaseException:
            self._log.close()
            raise

    def write(self, record: dict[str, Any]) -> None:
        ordered = {k: record[k] for k in FIELDS if k in record}
        ordered.update({k: v for k, v in record.items() if k not in ordered})
        self._log.append(json.dumps(ordered).encode("utf-8"))

    def close(self) -> None:
        self._log.close()

    def __enter__(self) -> LogWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
