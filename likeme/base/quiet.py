"""Native libraries' own messages kept off the user's terminal.

libpng, OpenCV and other C code print warnings straight to file descriptor 2, bypassing
Python: a user would see ``libpng warning: iCCP: too short`` before likeme's one line.
``native_stderr()`` points fd 2 at a temporary file around one native call and hands the
lines it caught to the caller, which decides what (if anything) to say.
"""

from __future__ import annotations

import os
import sys
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["native_stderr", "MAX_CAUGHT_BYTES"]

#: Most bytes of a native call's messages kept [bytes]; the rest is dropped.
MAX_CAUGHT_BYTES = 1 << 16


@contextmanager
def native_stderr() -> Iterator[list[str]]:
    """``with native_stderr() as caught: native_call()``: whatever the call writes to fd 2
    is kept out of the terminal; ``caught`` holds its lines once the block ends."""
    caught: list[str] = []
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield caught
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            text = sink.read(MAX_CAUGHT_BYTES).decode("utf-8", errors="replace")
            caught.extend(line for line in text.splitlines() if line.strip())
