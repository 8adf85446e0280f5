"""A resumable JSON Lines cache of finished robot runs: ``{"key": [...], "value": {...}}``
a line, appended and flushed one by one. A torn last line is cut off; a bad line
elsewhere is a DataError with its line number."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from likeme.core.errors import DataError

__all__ = ["RunCache"]


class RunCache:
    """``cache.get(key)`` / ``cache.put(key, value)``; ``path=None`` keeps it in memory."""

    def __init__(self, path: str | Path | None) -> None:
        self.path = None if path is None else Path(path)
        self._values: dict[tuple, Any] = {}
        self._file = None
        if self.path is None:
            return
        good = self._load()
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if self.path.exists():
            os.truncate(self.path, good)
        self._file = open(self.path, "ab")  # noqa: SIM115 - closed in close()

    def _load(self) -> int:
        assert self.path is not None
        try:
            data = self.path.read_bytes()
        except FileNotFoundError:
            return 0
        *lines, tail = data.split(b"\n")
        offset = 0
        for number, line in enumerate(lines, start=1):
            try:
                entry = json.loads(line)
                key, value = tuple(_freeze(entry["key"])), entry["value"]
            except (json.JSONDecodeError, UnicodeDecodeError, KeyError, TypeError):
                if number == len(lines) and not tail:
                    return offset
                raise DataError(f"{self.path}:{number}: not a cache line "
                                "({\"key\": [...], \"value\": ...}); delete the file to "
                                "start afresh") from None
            self._values[key] = value
            offset += len(line) + 1
        return offset

    def __contains__(self, key: tuple) -> bool:
        return tuple(key) in self._values

    def __len__(self) -> int:
        return len(self._values)

    def get(self, key: tuple) -> Any:
        return self._values[tuple(key)]

    def put(self, key: tuple, value: Any) -> None:
        self._values[tuple(key)] = value
        if self._file is not None:
            self._file.write((json.dumps({"key": list(key), "value": value}) + "\n").encode())
            self._file.flush()
            os.fsync(self._file.fileno())

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None

    def __enter__(self) -> RunCache:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _freeze(value: Any) -> Any:
    if isinstance(value, list):
        return tuple(_freeze(v) for v in value)
    return value
