"""Writing a whole folder atomically: build it under a temporary name beside the target,
rename it into place when complete; on any failure remove it, so nothing half-written is
ever left at the target."""

from __future__ import annotations

import os
import secrets
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from likeme.base.errors import DataError, LikemeError

__all__ = ["atomic_folder"]


@contextmanager
def atomic_folder(out: str | Path, *, error: type[LikemeError] = DataError,
                  what: str = "folder") -> Iterator[Path]:
    """Yield a new temporary folder; on success it becomes ``out`` (which must not exist,
    or be an empty folder). An OSError becomes ``error`` naming ``out``."""
    out = Path(out)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise error(f"{out}: already exists; give a new folder for the {what}")
    tmp = out.with_name(f".{out.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
    try:
        tmp.mkdir(parents=True)
        yield tmp
        os.replace(tmp, out)
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        raise error(f"{out}: cannot write the {what} ({exc.strerror or exc})") from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
