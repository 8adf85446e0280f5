"""A resumable JSON Lines cache of finished robot runs: ``{"key": [...], "value": {...}}``
a line, appended and synced one by one. One process writes it at a time: the cache is
locked while open (a second one is refused at once, naming the holder's pid) and read
under the lock. Only a run cache is opened (a file whose first line is not a cache line is
refused, untouched). An unterminated last line that is whole JSON lost only its newline
and is kept; any other is torn, moved to ``CACHE.torn`` and cut off; any bad complete
line is a DataError with its line number."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from likeme.base.appendlog import AppendLog
from likeme.base.errors import DataError
from likeme.base.files import load_json

__all__ = ["RunCache"]


class RunCache:
    """``cache.get(key)`` / ``cache.put(key, value)``; ``path=None`` keeps it in memory."""

    def __init__(self, path: str | Path | None) -> None:
        self.path = None if path is None else Path(path)
        self._values: dict[tuple, Any] = {}
        self._log: AppendLog | None = None
        if self.path is None:
            return
        self._log = AppendLog(self.path, what="run cache", recognise=_is_cache_line)
        try:
            lines, tail = self._log.split()
            whole = _is_json(tail)
            self._load([*lines, tail] if whole else lines)
            if whole:
                self._log.end_tail()
            else:
                self._log.cut_torn()
        except BaseException:
            self.close()
            raise

    def _load(self, lines: list[bytes]) -> None:
        for number, line in enumerate(lines, start=1):
            where = f"{self.path}:{number}"
            entry = load_json(line, where=where)
            try:
                key, value = tuple(_freeze(entry["key"])), entry["value"]
                hash(key)
            except (KeyError, TypeError):
                raise DataError(f"{where}: not a cache line ({{\"key\": [...], \"value\": "
                                "...}); delete the file to start afresh") from None
            self._values[key] = value

    def __contains__(self, key: tuple) -> bool:
        return tuple(key) in self._values

    def __len__(self) -> int:
        return len(self._values)

    def get(self, key: tuple) -> Any:
        return self._values[tuple(key)]

    def put(self, key: tuple, value: Any) -> None:
        self._values[tuple(key)] = value
        if self._log is not None:
            self._log.append(json.dumps({"key": list(key), "value": value}).encode())

    def close(self) -> None:
        if self._log is not None:
            self._log.close()
            self._log = None

    def __enter__(self) -> RunCache:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


#: How every cache line starts.
_START = json.dumps({"key": []})[:-4].encode("ascii")


def _is_json(line: bytes) -> bool:
    try:
        json.loads(line)
    except ValueError:
        return False
    return True


def _is_cache_line(line: bytes, terminated: bool) -> bool:
    """A cache line's start (a torn one only as the file's only line)."""
    return line.startswith(_START) or (not terminated and _START.startswith(line))


def _freeze(value: Any) -> Any:
    if isinstance(value, list):
        return tuple(_freeze(v) for v in value)
    if isinstance(value, dict):
        raise TypeError("a key holds an object")
    return value
