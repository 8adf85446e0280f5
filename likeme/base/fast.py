"""Two of numpy's and dataclasses' steps without their Python-level wrappers, for hot paths
(a frame's detections, a decision): the same objects and the same floats, fewer calls.

- :func:`assemble`: a frozen dataclass from every field, without its ``__init__`` (one
  ``object.__setattr__`` per field). Only for classes whose ``__init__`` checks nothing;
  each caller's test pins the result equal to the constructor's.
- :func:`mean_rows`: ``a.mean(axis=0)`` of a float array as its own two steps, a sum along
  axis 0 divided in place by the count.
"""

from __future__ import annotations

from typing import Any, TypeVar

import numpy as np

__all__ = ["assemble", "mean_rows"]

T = TypeVar("T")


def assemble(cls: type[T], **fields: Any) -> T:
    """``cls(**fields)`` for a frozen dataclass with no checks, given every field."""
    out = object.__new__(cls)
    out.__dict__.update(fields)
    return out


def mean_rows(a: np.ndarray) -> np.ndarray:
    """``a.mean(axis=0)`` of a float array (n, ...), the same floats."""
    total = np.add.reduce(a, axis=0)
    return np.true_divide(total, np.intp(len(a)), out=total, casting="unsafe")
