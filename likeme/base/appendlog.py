"""The one writer of append-only JSON Lines files (the exploration log, the run cache).

``AppendLog(path)`` opens the file and takes an exclusive advisory lock on it
(``fcntl.flock``) that it holds until ``close()``: a second process asking for the same
file is refused at once with a LockedError naming the holder's pid. The file's content is
read *under the lock* (``data``), so what a resume plans from is what no one else can
change.

The log is only ever a log: only a regular file is opened (a device, a FIFO or a folder
is refused), and a non-empty file is read only if its first line is one the caller
recognises (``recognise``: e.g. the log's header) -- anything else is refused, untouched. The
ends are looked at first, with bounded reads: a line longer than ``max_line`` bytes is
refused before the file is read whole. An unterminated last line is what a killed writer
leaves: ``split`` separates it; ``end_tail()`` keeps it (adds its newline) when it is a
complete line, and ``cut_torn()`` moves it to ``PATH.torn`` (appended, synced) before
cutting it off, so nothing is lost. Each ``append`` is one line, flushed and synced; if
it fails (e.g. a full disk), the partial line is cut off again before the error is
raised, so the file never holds half a line.
"""

from __future__ import annotations

import errno
import fcntl
import os
import stat
from collections.abc import Callable
from pathlib import Path

from likeme.base.errors import DataError, LikemeError, LockedError, os_error_text

__all__ = ["AppendLog", "check_ends", "split_lines", "torn_path", "MAX_LOG_BYTES",
           "MAX_LOG_LINE_BYTES"]

#: Largest append-only log read whole for a resume [bytes]: 1 GiB is ~3 million trials.
MAX_LOG_BYTES = 1 << 30
#: Longest line of an append-only log [bytes]: a trial is ~300 bytes, a log's header (a
#: whole domain file) a few MiB at most. A longer unterminated tail is no torn line.
MAX_LOG_LINE_BYTES = 4 << 20
#: Suffix of the file beside a log that keeps the torn tails cut off it.
TORN_SUFFIX = ".torn"

#: ``recognise(first_line, terminated)``: whether a file whose first line (without its
#: newline; ``terminated`` False when it has none) is ``first_line`` may be appended to.
Recognise = Callable[[bytes, bool], bool]


def torn_path(path: str | Path) -> Path:
    """Where the torn tails cut off the log ``path`` are kept: ``PATH.torn``."""
    path = Path(path)
    return path.with_name(path.name + TORN_SUFFIX)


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


def check_ends(fd: int, *, path: Path, what: str, error: type[LikemeError],
               recognise: Recognise | None, max_line: int = MAX_LOG_LINE_BYTES) -> None:
    """Refuse, untouched, the file open as ``fd`` when its first line is not
    recognised (``recognise``) or its last line is unterminated and longer than ``max_line`` [bytes]
    -- with two reads of at most ``max_line + 1`` bytes, before the file is read whole."""
    size = os.fstat(fd).st_size
    if size == 0:
        return
    span = min(size, max_line + 1)
    head = os.pread(fd, span, 0)
    end = head.find(b"\n")
    first, terminated = (head, False) if end < 0 else (head[:end], True)
    if (not terminated and size > max_line) or (
            recognise is not None and not recognise(first, terminated)):
        raise error(f"{path}: its first line is no {what} line; refused, the file is "
                    "left untouched (give a new file)")
    if size > max_line and b"\n" not in os.pread(fd, span, size - span):
        raise error(f"{path}: its last line has no newline and is longer than any {what} "
                    f"line ({max_line} bytes): not a torn line; refused, the file is left "
                    "untouched")


class AppendLog:
    """An append-only file held exclusively from construction to ``close()``.

    ``data``: the file's bytes when it was locked. Errors are ``error`` (default
    DataError) naming the path; a lock held elsewhere is a LockedError. ``recognise``
    (None: any first line) decides whether a non-empty file is one to append to;
    ``max_line`` [bytes] is the longest line the format allows."""

    def __init__(self, path: str | Path, *, what: str = "log",
                 error: type[LikemeError] = DataError, recognise: Recognise | None = None,
                 max_line: int = MAX_LOG_LINE_BYTES) -> None:
        self.path = Path(path)
        self.what = what
        self._error = error
        self._max_line = max_line
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_APPEND | os.O_NONBLOCK,
                         0o666)
        except OSError as exc:
            raise error(f"cannot open {what}: {os_error_text(exc, self.path)}") from None
        self._fd: int | None = fd
        try:
            if not stat.S_ISREG(os.fstat(fd).st_mode):
                raise error(f"{self.path}: is not a regular file (a device, a FIFO or a "
                            f"socket); expected a {what} file")
            self._lock()
            check_ends(fd, path=self.path, what=what, error=error,
                       recognise=recognise, max_line=max_line)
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
        """Move an unterminated last line to ``PATH.torn`` (appended, with a newline,
        synced) and cut it off the file; its 1-based line number, or 0."""
        complete, tail = self.split()
        if not tail:
            return 0
        self._keep_torn(tail)
        self._truncate(len(self.data) - len(tail))
        self.data = self.data[:len(self.data) - len(tail)]
        return len(complete) + 1

    def end_tail(self) -> None:
        """Add the missing newline of an unterminated last line (a complete one)."""
        if self.data and not self.data.endswith(b"\n"):
            self.append(b"")
            self.data += b"\n"

    def _keep_torn(self, tail: bytes) -> None:
        where = torn_path(self.path)
        try:
            fd = os.open(where, os.O_WRONLY | os.O_CREAT | os.O_APPEND | os.O_NONBLOCK,
                         0o666)
        except OSError as exc:
            raise self._error(f"cannot keep the torn line: {os_error_text(exc, where)}") \
                from None
        try:
            if not stat.S_ISREG(os.fstat(fd).st_mode):
                raise self._error(f"{where}: is not a regular file; cannot keep the torn "
                                  f"line of {self.path} there")
            payload, written = tail + b"\n", 0
            while written < len(payload):
                written += os.write(fd, payload[written:])
            os.fsync(fd)
        except OSError as exc:
            raise self._error(f"cannot keep the torn line: {os_error_text(exc, where)}") \
                from None
        finally:
            os.close(fd)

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
