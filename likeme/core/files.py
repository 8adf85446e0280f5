"""Writing files so that a failure never leaves a half-written or changed file."""

from __future__ import annotations

import os
import secrets
from pathlib import Path

from likeme.core.errors import DataError, LikemeError

__all__ = ["write_atomic"]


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
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        with os.fdopen(fd, "wb") as fh:
            fh.write(payload)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        thing = f" {what}" if what else ""
        raise error(f"{path}: cannot write{thing} ({exc.strerror or exc})") from None
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path
