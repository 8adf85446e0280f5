"""Reading and writing files so that nothing is half-written and nothing is read unbounded.

``write_atomic`` is the one writer of whole files; ``read_bounded`` refuses a file larger
than a documented limit *before* reading it (and anything that is not a regular file);
``load_json`` turns every way a JSON text can fail -- bad syntax, nesting deep enough to
exhaust the parser -- into one line. Every OSError becomes ``error`` naming the path and
the cause.
"""

from __future__ import annotations

import json
import os
import re
import secrets
import stat
import tomllib
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from likeme.base.errors import DataError, LikemeError, os_error_text

__all__ = ["write_atomic", "make_folder", "read_bounded", "open_regular", "load_json",
           "load_toml", "read_toml", "MAX_JSON_DEPTH"]

#: Deepest nesting of arrays/objects a likeme JSON file may have; the deepest real one
#: (a model's counts) has 5 levels. Checked before parsing, so the parser's recursion
#: limit is never reached.
MAX_JSON_DEPTH = 64
_STRING = re.compile(rb'"(?:[^"\\]|\\.)*"', re.DOTALL)
_CHUNK = 1 << 20  # [bytes] read at a time
_OPEN = np.frombuffer(b"[{", dtype=np.uint8)
_CLOSE = np.frombuffer(b"]}", dtype=np.uint8)


def write_atomic(path: str | Path, data: str | bytes, *,
                 error: type[LikemeError] = DataError, what: str = "") -> Path:
    """Write ``data`` (text is UTF-8) to ``path`` atomically: a temporary file in the same
    folder, synced to disk, then renamed over ``path``. On any failure the old file (if
    any) is untouched and the temporary file is gone; an OSError becomes ``error``
    naming the path (and ``what`` it is, e.g. "model"). The new file's mode follows the
    umask, as ``open`` would."""
    path = Path(path)
    payload = data.encode("utf-8") if isinstance(data, str) else data
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
    try:
        _check_replaceable(path)
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        with os.fdopen(fd, "wb") as fh:
            fh.write(payload)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        _remove(tmp)
        thing = f" {what}" if what else ""
        cause = exc.strerror or str(exc)
        raise error(f"{path}: cannot write{thing} ({cause})") from None
    except BaseException:
        _remove(tmp)
        raise
    return path


def _check_replaceable(path: Path) -> None:
    """Only a regular file (or nothing) may be replaced: never a folder or a device."""
    try:
        info = os.stat(path)
    except FileNotFoundError:
        return
    if stat.S_ISDIR(info.st_mode):
        raise IsADirectoryError(21, "Is a directory", str(path))
    if not stat.S_ISREG(info.st_mode):
        raise OSError(0, "not a regular file: refusing to replace it", str(path))


def _remove(path: Path) -> None:
    try:
        path.unlink(missing_ok=True)
    except OSError:  # e.g. its folder is not a folder: then it was never made
        pass


def make_folder(path: str | Path, *, error: type[LikemeError] = DataError,
                what: str = "output folder") -> Path:
    """Create the folder ``path`` (and its parents) if needed; ``error`` naming the path
    and the cause if it is a file, below a file, or cannot be made."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise error(f"{path}: is a file, not a folder; expected an {what}")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise error(f"cannot create {what}: {os_error_text(exc, path)}") from None
    return path


def open_regular(path: str | Path, *, error: type[LikemeError] = DataError,
                 what: str = "file") -> BinaryIO:
    """``path`` opened for binary reading, refused with ``error`` naming the path and the
    cause if it is missing, unreadable, a folder or anything but a regular file."""
    path = Path(path)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except FileNotFoundError:
        raise error(f"{path}: no such {what}") from None
    except OSError as exc:
        raise error(f"cannot read {what}: {os_error_text(exc, path)}") from None
    info = os.fstat(fd)
    if not stat.S_ISREG(info.st_mode):
        os.close(fd)
        kind = "a folder" if stat.S_ISDIR(info.st_mode) else "not a regular file"
        raise error(f"{path}: is {kind}; expected a {what}")
    return os.fdopen(fd, "rb")


def read_bounded(path: str | Path, *, limit: int, error: type[LikemeError] = DataError,
                 what: str = "file") -> bytes:
    """The bytes of the regular file ``path``, refused with ``error`` (naming the path, the
    size and ``limit`` [bytes]) when it is larger -- checked before reading, and again
    while reading in case it grows. A missing file, a folder, a device or an OS failure
    is ``error`` naming the path and the cause."""
    path = Path(path)
    with open_regular(path, error=error, what=what) as fh:
        try:
            size = os.fstat(fh.fileno()).st_size
            if size > limit:
                raise error(f"{path}: {what} is {size} bytes, more than the limit of {limit} "
                            "bytes")
            chunks, got = [], 0
            while got <= limit and (chunk := fh.read(min(_CHUNK, limit + 1 - got))):
                chunks.append(chunk)  # read(n) would allocate n bytes up front
                got += len(chunk)
            data = b"".join(chunks)
        except OSError as exc:
            raise error(f"cannot read {what}: {os_error_text(exc, path)}") from None
    if len(data) > limit:
        raise error(f"{path}: {what} grew past the limit of {limit} bytes while being read")
    return data


def _too_deep(text: str | bytes, limit: int) -> bool:
    """Whether brackets nest deeper than ``limit``; brackets inside strings do not count."""
    data = text.encode("utf-8", "surrogatepass") if isinstance(text, str) else text
    if data.count(b"[") + data.count(b"{") <= limit:
        return False
    codes = np.frombuffer(_STRING.sub(b'""', data), dtype=np.uint8)
    step = np.isin(codes, _OPEN).astype(np.int64) - np.isin(codes, _CLOSE)
    return bool(step.size) and int(np.cumsum(step).max()) > limit


def load_json(text: str | bytes, *, where: str, error: type[LikemeError] = DataError) -> Any:
    """Parse JSON; ``error`` naming ``where`` for bad syntax, bad UTF-8 or nesting deeper
    than MAX_JSON_DEPTH (which would otherwise exhaust Python's recursion limit)."""
    if _too_deep(text, MAX_JSON_DEPTH):
        raise error(f"{where}: JSON nested deeper than {MAX_JSON_DEPTH} levels")
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise error(f"{where}: not valid JSON ({exc.msg} at line {exc.lineno} column "
                    f"{exc.colno})") from None
    except UnicodeDecodeError:
        raise error(f"{where}: not valid JSON (not UTF-8)") from None
    except ValueError as exc:  # an integer of more than sys.get_int_max_str_digits() digits
        raise error(f"{where}: not valid JSON ({str(exc).split(';')[0]})") from None
    except RecursionError:  # pragma: no cover - the depth check comes first
        raise error(f"{where}: JSON nested too deeply") from None


def load_toml(text: str, *, where: str, error: type[LikemeError] = DataError) -> Any:
    """Parse TOML; ``error`` naming ``where`` for bad syntax, an integer too long to
    convert, or nesting past the parser's recursion limit."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{where}: not valid TOML ({exc})") from None
    except ValueError as exc:  # an integer of more than sys.get_int_max_str_digits() digits
        raise error(f"{where}: not valid TOML ({str(exc).split(';')[0]})") from None
    except RecursionError:
        raise error(f"{where}: TOML nested too deeply") from None


def read_toml(path: str | Path, *, limit: int, error: type[LikemeError] = DataError,
              what: str = "TOML file") -> Any:
    """The TOML file at ``path`` parsed: read within ``limit`` bytes (:func:`read_bounded`),
    UTF-8, then :func:`load_toml`; every failure is ``error`` naming the path."""
    raw = read_bounded(path, limit=limit, error=error, what=what)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise error(f"{path}: {what} is not UTF-8 text") from None
    return load_toml(text, where=str(path), error=error)
