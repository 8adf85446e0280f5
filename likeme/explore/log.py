"""The exploration log: JSON Lines, one trial a line, appended and flushed trial by trial.

Each line is DESIGN's experience (``kind``, ``state``, ``action``, ``next_state`` = the
final state *as perception saw it*) plus ``true_state`` (the robot's ground truth),
``completed``, ``reason``, ``seed``, ``trial``, ``sim_seconds`` and ``wall_seconds``.

The first line is a header naming the domain the log was explored in
(``core.experience.LOG_FORMAT``), so ``learn`` needs no ``--domain`` for it.

Reading for a resume is strict: a torn last line (no newline, or not JSON: what a
killed writer leaves) is reported so it can be cut off and redone; a bad line anywhere
else is a DataError naming its line number.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, BinaryIO

from likeme.core.errors import DataError
from likeme.core.experience import is_header, parse_record

__all__ = ["FIELDS", "LogContents", "read_log", "LogWriter", "trial_key"]

#: Keys of a log line, in the order they are written.
FIELDS = ("kind", "state", "action", "next_state", "true_state", "completed", "reason",
          "seed", "trial", "sim_seconds", "wall_seconds")
_REQUIRED = ("kind", "state", "action", "next_state", "trial", "seed")


@dataclass(frozen=True)
class LogContents:
    """What a log holds: its complete records, the byte length they occupy, and
    whether a torn last line followed them (``torn_line``, 1-based, or 0)."""

    records: list[dict[str, Any]]
    good_bytes: int
    torn_line: int
    header: dict[str, Any] | None = None


def trial_key(record: dict[str, Any]) -> tuple[str, str, str, int]:
    """(kind, state, action, trial): what identifies a trial in a log."""
    return (record["kind"], record["state"], record["action"], int(record["trial"]))


def _parse(line: bytes, where: str) -> dict[str, Any]:
    record = parse_record(line, where, _REQUIRED, what="an exploration log line")
    if isinstance(record["trial"], bool) or not isinstance(record["trial"], int):
        raise DataError(f"{where}: 'trial' must be an integer, got {record['trial']!r}")
    return record


def read_log(path: str | Path) -> LogContents:
    """Read an exploration log; a missing file is an empty log."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        return LogContents([], 0, 0)
    *complete, tail = data.split(b"\n")  # tail: bytes after the final newline
    records: list[dict[str, Any]] = []
    header = None
    offset = 0
    for number, line in enumerate(complete, start=1):
        if line.strip():
            try:
                first = number == 1 and is_header(parse_record(line, f"{path}:1", ()))
                if first:
                    header = parse_record(line, f"{path}:1", ())
                else:
                    records.append(_parse(line, f"{path}:{number}"))
            except DataError:
                if number == len(complete) and not tail:
                    return LogContents(records, offset, number, header)  # a torn final line
                raise
        offset += len(line) + 1
    if tail:  # no newline at the end: the writer died in the middle of the line
        return LogContents(records, offset, len(complete) + 1, header)
    return LogContents(records, offset, 0, header)


class LogWriter:
    """Append records to a log, one line each, flushed and synced to disk at once.

    Opening truncates the file to ``good_bytes`` first (cutting off a torn line); a new
    (empty) log starts with ``header`` when one is given."""

    def __init__(self, path: str | Path, *, good_bytes: int | None = None,
                 header: dict[str, Any] | None = None) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if good_bytes is not None and self.path.exists():
            os.truncate(self.path, good_bytes)
        self._file: BinaryIO = open(self.path, "ab")  # noqa: SIM115 - closed in close()
        if header is not None and self._file.tell() == 0:
            self._append(header)

    def write(self, record: dict[str, Any]) -> None:
        ordered = {k: record[k] for k in FIELDS if k in record}
        ordered.update({k: v for k, v in record.items() if k not in ordered})
        self._append(ordered)

    def _append(self, record: dict[str, Any]) -> None:
        self._file.write((json.dumps(record) + "\n").encode("utf-8"))
        self._file.flush()
        os.fsync(self._file.fileno())

    def close(self) -> None:
        self._file.close()

    def __enter__(self) -> LogWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
