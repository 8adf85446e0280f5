"""The demonstrations a teacher has given so far, read from a JSON Lines file: one
``{"kind": ..., "initial": ..., "final": ...}`` a line (other keys are ignored), the
seed of the teacher's belief (likeme.core.uncertainty.teacher)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from likeme.base.errors import DataError, LikemeError
from likeme.base.files import load_json, read_bounded
from likeme.core import Domain
from likeme.core.uncertainty.teacher import allowed_cells, demonstration_counts, teacher_weights

__all__ = ["MAX_DEMONSTRATION_BYTES", "read_demonstrations", "teacher_from_file"]

#: Largest demonstrations file read [bytes]: 16 MiB is some hundred thousand lines.
MAX_DEMONSTRATION_BYTES = 16 << 20
_KEYS = ("kind", "initial", "final")


def read_demonstrations(path: str | Path, domain: Domain) -> list[tuple[str, str, str]]:
    """``(kind, initial, final)`` of every line of ``path``; DataError naming the file,
    the line and the key for a bad one."""
    text = read_bounded(path, limit=MAX_DEMONSTRATION_BYTES, what="demonstrations file")
    out = []
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        where = f"{path}:{number}"
        entry = load_json(line, where=where)
        if not isinstance(entry, dict):
            raise DataError(f"{where}: not a demonstration (an object with keys "
                            f"{', '.join(_KEYS)})")
        for key in _KEYS:
            if not isinstance(entry.get(key), str):
                raise DataError(f"{where}: key {key!r} must be a name, got "
                                f"{entry.get(key)!r}")
        demo = (entry["kind"], entry["initial"], entry["final"])
        try:
            demonstration_counts(domain, [demo])
        except LikemeError as exc:
            raise DataError(f"{where}: {exc}") from None
        out.append(demo)
    return out


def teacher_from_file(path: str | Path, domain: Domain) -> np.ndarray:
    """``(K, S, G)``: the teacher's belief (likeme.core.uncertainty.teacher) seeded by the
    demonstrations in ``path``."""
    demos = read_demonstrations(path, domain)
    return teacher_weights(demonstration_counts(domain, demos), allowed_cells(domain))
