"""How the command tests run ``likeme``: in this process through ``likeme.cli.main(argv)``
(the same parser, the same one-line errors and exit codes, no interpreter start-up), or,
where the process itself is the point (a traceback, a signal, the installed entry point),
as a real subprocess."""

from __future__ import annotations

import contextlib
import io
import os
import signal
import subprocess
import sys
from pathlib import Path

__all__ = ["likeme", "likeme_process", "hears_ctrl_c", "TIMEOUT"]

#: [s] a command test that runs longer than this has hung.
TIMEOUT = 120


def likeme(*args: object, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    """``likeme ARGS`` (each argument as text) in ``cwd``, run in this process: its exit
    status and what it printed, as a CompletedProcess."""
    from likeme.cli import main

    argv = [str(a) for a in args]
    out, err = io.StringIO(), io.StringIO()
    here = Path.cwd()
    try:
        if cwd is not None:
            os.chdir(cwd)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main(argv)
            except SystemExit as exc:  # argparse's --help and usage errors
                code = exc.code if isinstance(exc.code, int) else 2
    finally:
        os.chdir(here)
    return subprocess.CompletedProcess(["likeme", *argv], code, out.getvalue(), err.getvalue())


def likeme_process(*args: object, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    """``python -m likeme.cli ARGS`` (each argument as text) in ``cwd``: a real process."""
    return subprocess.run([sys.executable, "-m", "likeme.cli", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd, timeout=TIMEOUT)


def hears_ctrl_c() -> None:
    """A ``preexec_fn`` for a child the test interrupts: SIGINT back to its default. A shell
    starts a background job with SIGINT ignored, and a program keeps an ignore it inherits
    (``nohup`` relies on it), so a suite started in the background would otherwise send its
    Ctrl-C to a child that never hears it."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
