"""The one way the command tests run ``likeme``: a real subprocess, its output as text."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

#: [s] a command test that runs longer than this has hung.
TIMEOUT = 120


def likeme(*args: object, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """``python -m likeme.cli ARGS`` (each argument as text) in ``cwd``."""
    return subprocess.run([sys.executable, "-m", "likeme.cli", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd, timeout=TIMEOUT)
