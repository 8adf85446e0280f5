"""Writing a whole folder atomically: build it under a temporary name beside the target,
rename it into place when complete; on any failure remove it, so nothing half-written is
ever left at the target. A run killed outright (``kill -9``, a power cut) cannot remove its
temporary folder: the next run for the same target does, when the folder's writer is gone
(its pid is not running, and no one holds the lock the writer keeps on the folder)."""

from __future__ import annotations

import fcntl
import glob
import os
import re
import secrets
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from likeme.base.errors import DataError, LikemeError

__all__ = ["atomic_folder", "sweep_leftovers"]

#: Temporary folder of a run writing ``out``: ``.NAME.PID.TOKEN.tmp`` beside it.
_TEMP = ".{name}.{pid}.{token}.tmp"


def _temp(out: Path) -> Path:
    return out.with_name(_TEMP.format(name=out.name, pid=os.getpid(),
                                      token=secrets.token_hex(4)))


def _running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # e.g. EPERM: it runs, as someone else
        return True
    return True


def _hold(folder: Path) -> int | None:
    """An fd of ``folder`` with an exclusive lock on it, or None when someone holds it."""
    try:
        fd = os.open(folder, os.O_RDONLY | os.O_DIRECTORY)
    except OSError:
        return None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        return None
    return fd


def sweep_leftovers(out: str | Path) -> list[Path]:
    """Remove the temporary folders that killed runs writing ``out`` left beside it; the
    folders removed. A folder whose writer may still run is left alone."""
    out = Path(out)
    removed = []
    pattern = _TEMP.format(name=glob.escape(out.name), pid="*", token="*")
    exact = re.compile(rf"\.{re.escape(out.name)}\.(\d+)\.[0-9a-f]{{8}}\.tmp")
    for old in out.parent.glob(pattern):
        found = exact.fullmatch(old.name)
        if not found or old.is_symlink() or not old.is_dir() or _running(int(found[1])):
            continue
        fd = _hold(old)
        if fd is None:
            continue
        try:
            shutil.rmtree(old, ignore_errors=True)
        finally:
            os.close(fd)
        removed.append(old)
    return removed


@contextmanager
def atomic_folder(out: str | Path, *, error: type[LikemeError] = DataError,
                  what: str = "folder") -> Iterator[Path]:
    """Yield a new temporary folder; on success it becomes ``out`` (which must not exist,
    or be an empty folder). An OSError becomes ``error`` naming ``out``."""
    out = Path(out)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise error(f"{out}: already exists; give a new folder for the {what}")
    sweep_leftovers(out)
    tmp = _temp(out)
    fd = None
    try:
        tmp.mkdir(parents=True)
        fd = _hold(tmp)  # held while writing: a sweep leaves the folder alone
        yield tmp
        os.replace(tmp, out)
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        raise error(f"{out}: cannot write the {what} ({exc.strerror or exc})") from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    finally:
        if fd is not None:
            os.close(fd)
