"""A progress bar (trials done, rate, time left) on stderr, or nothing at all."""

from __future__ import annotations

import sys
from typing import Any

__all__ = ["progress_bar"]


class _Silent:
    def update(self, n: int = 1) -> None:
        pass

    def set_postfix_str(self, text: str) -> None:
        pass

    def close(self) -> None:
        pass

    def __enter__(self) -> _Silent:
        return self

    def __exit__(self, *exc: object) -> None:
        pass


def progress_bar(total: int, *, desc: str, enabled: bool = True, initial: int = 0) -> Any:
    """A tqdm bar on stderr with ``update(n)``, ``set_postfix_str(s)``, ``close()``;
    a silent stand-in when ``enabled`` is false."""
    if not enabled:
        return _Silent()
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, desc=desc, unit="trial", file=sys.stderr,
                dynamic_ncols=True, mininterval=0.5, smoothing=0.1)
