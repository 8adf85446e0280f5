"""The one writer of append-only JSON Lines files (the exploration log, the run cache).

``AppendLog(path)`` opens the file and takes an exclusive advisory lock on it
(``fcntl.flock``) that it holds until ``close()``: a second process asking for the same
file is refused at once with a LockedError naming the holder's pid. The file's content is
read *under the lock* (``data``), so what a resume plans from is what no one else can
change. Only an unterminated last line is torn (what a killed writer leaves): ``split``
separates it, and ``cut_torn()`` removes it. Each ``append`` is one line, flushed and
synced; if it fails (e.g. a full disk), the partial line is cut off again before the
error is raised, so the file never holds half a line.
"""

from __future__ import annotations

import errno
import fcntl
import os
from pathlib import Path

from likeme.base.errors import DataError, LikemeError, LockedError, os_error_text

__all__ = ["AppendLog", "split_lines", "MAX_LOG_BYTES"]

#: Largest append-only log read whole for a resume [bytes]: 1 GiB is ~3 million trials.
MAX_LOG_BYTES = 1 << 30


def split_lines(data: bytes) -> tuple[list[bytes], bytes]:
    """(complete lines without their newline, the unterminated tail or b"")."""
    *complete, tail = data.split(b"\n")
    return complete, tail


def _holder(fd: int) -> str:
    """The pid holding a lock on the file open as ``fd``, from /proc/locks (Linux), or
    "" when it cannot be told."""
    info = os.fstat(fd)
    ident = f"{os.major(info.st_dev):02x}:{os.minor(info.st_dev):02x}:{info.st_ino}"
    try:
        with open("/proc/locks", encoding="ascii", errors="replace") as fh:
            for line in fh:
                parts = line.split()
                if len(parts) >= 6 and parts[1] == "FLOCK" and parts[5] == ident:
                    return parts[4]
    except OSError:
        pass
    return ""


class AppendLog:
    """An append-only file held exclusively from construction to ``close()``.

    ``data``: the file's bytes when it was locked. Errors are ``error`` (default
    DataError) naming the path; a lock held elsewhere is a LockedError."""

    def __init__(self, path: str | Path, *, what: str = "log",
                 error: type[LikemeError] = DataError) -> None:
        self.path = Path(path)
        self.what = what
        self._error = error
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_APPEND, 0o666)
        except OSError as exc:
            raise error(f"cannot open {what}: {os_error_text(exc, self.path)}") from None
        self._fd: int | None = fd
        try:
            self._lock()
            self.data = self._read()
        except BaseException:
            self.close()
            raise

    def _lock(self) -> None:
        assert self._fd is not None
        try:
            fcntl.flock(self._fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            if exc.errno not in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                raise self._error(f"cannot lock {self.what}: "
                                  f"{os_error_text(exc, self.path)}") from None
            pid = _holder(self._fd)
            who = f"process {pid}" if pid else "another process"
            raise LockedError(f"{self.path}: {self.what} is in use by {who} (one writer per "
                              f"{self.what}); wait for it to finish or use another file") from None

    def _read(self) -> bytes:
        assert self._fd is not None
        size = os.fstat(self._fd).st_size
        if size > MAX_LOG_BYTES:
            raise self._error(f"{self.path}: {self.what} is {size} bytes, more than the limit "
                              f"of {MAX_LOG_BYTES} bytes")
        chunks, offset = [], 0
        while offset < size:
            chunk = os.pread(self._fd, min(1 << 24, size - offset), offset)
            if not chunk:
                break
            chunks.append(chunk)
            offset += len(chunk)
        return b"".join(chunks)

    def split(self) -> tuple[list[bytes], bytes]:
        """``split_lines(self.data)``."""
        return split_lines(self.data)

    def cut_torn(self) -> int:
        """Cut an unterminated last line off the file; its 1-based line number, or 0."""
        complete, tail = self.split()
        if not tail:
            return 0
        self._truncate(len(self.data) - len(tail))
        self.data = self.data[:len(self.data) - len(tail)]
        return len(complete) + 1

    def _truncate(self, size: int) -> None:
        assert self._fd is not None
        try:
            os.ftruncate(self._fd, size)
            os.fsync(self._fd)
        except OSError as exc:
            raise self._error(f"cannot write {self.what}: {os_error_text(exc, self.path)}") \
                from None

    def append(self, line: bytes) -> None:
        """Write one line (``line`` without its newline), flushed and synced to disk."""
        if self._fd is None:
            raise self._error(f"{self.path}: {self.what} is closed")
        size = os.fstat(self._fd).st_size
        payload = line + b"\n"
        try:
            written = 0
            while written < len(payload):
                written += os.write(self._fd, payload[written:])
            os.fsync(self._fd)
        except OSError as exc:
            cause = os_error_text(exc, self.path)
            try:
                os.ftruncate(self._fd, size)  # no half line is left behind
            except OSError:
                pass
            raise self._error(f"cannot write {self.what}: {cause}") from None

    def close(self) -> None:
        """Release the lock and close the file (idempotent)."""
        if self._fd is not None:
            fd, self._fd = self._fd, None
            os.close(fd)

    def __enter__(self) -> AppendLog:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
