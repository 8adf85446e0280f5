"""Checked reading of TOML values: each bad value is one DomainError naming file and key."""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any, TypeVar

from likeme.base.errors import DomainError

T = TypeVar("T")

__all__ = ["Where", "table", "keys", "number", "vector", "point", "triple", "interval", "span",
           "flag", "name", "text"]


class Where:
    """The file (or "paper", or a caller's label) a value came from, to name in errors."""

    def __init__(self, source: str) -> None:
        self.source = source

    def error(self, key: str, message: str) -> DomainError:
        return DomainError(f"{self.source}: {key}: {message}" if key else
                           f"{self.source}: {message}")


def table(where: Where, key: str, value: Any) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise where.error(key, f"must be a table, got {value!r}")
    return value


def keys(where: Where, key: str, value: Mapping[str, Any], allowed: Iterable[str],
         required: Iterable[str] = ()) -> None:
    allowed = tuple(allowed)
    for k in value:
        if k not in allowed:
            prefix = f"{key}." if key else ""
            raise where.error(f"{prefix}{k}", f"unknown key; valid: {', '.join(allowed)}")
    for k in required:
        if k not in value:
            raise where.error(key, f"missing key {k!r}")


def number(where: Where, key: str, value: Any, *, positive: bool = False,
           minimum: float | None = None) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise where.error(key, f"must be a finite number, got {value!r}")
    if positive and value <= 0:
        raise where.error(key, f"must be > 0, got {value!r}")
    if minimum is not None and value < minimum:
        raise where.error(key, f"must be >= {minimum:g}, got {value!r}")
    return float(value)


def vector(where: Where, key: str, value: Any, n: int | tuple[int, ...], *,
           positive: bool = False) -> tuple[float, ...]:
    sizes = (n,) if isinstance(n, int) else n
    if not isinstance(value, list) or len(value) not in sizes:
        want = " or ".join(str(s) for s in sizes)
        raise where.error(key, f"must be a list of {want} numbers, got {value!r}")
    return tuple(number(where, f"{key}[{i}]", v, positive=positive) for i, v in enumerate(value))


def point(where: Where, key: str, value: Any, *, positive: bool = False) -> tuple[float, float]:
    """A list of 2 numbers, as a pair (see :func:`vector`)."""
    x, y = vector(where, key, value, 2, positive=positive)
    return x, y


def triple(where: Where, key: str, value: Any, *,
           positive: bool = False) -> tuple[float, float, float]:
    """A list of 3 numbers, as a triple (see :func:`vector`)."""
    x, y, z = vector(where, key, value, 3, positive=positive)
    return x, y, z


def interval(where: Where, key: str, value: Any) -> tuple[float, float]:
    lo, hi = vector(where, key, value, 2)
    if not lo < hi:
        raise where.error(key, f"must be [low, high] with low < high, got {value!r}")
    return lo, hi


def span(where: Where, key: str, value: Any) -> tuple[float, float]:
    """[from, to] with from != to, in either order (drawn as from + (to - from) * u)."""
    a, b = vector(where, key, value, 2)
    if a == b:
        raise where.error(key, f"must be [from, to] with from != to, got {value!r}")
    return a, b


def flag(where: Where, key: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise where.error(key, f"must be true or false, got {value!r}")
    return value


def text(where: Where, key: str, value: Any) -> str:
    if not isinstance(value, str) or not value:
        raise where.error(key, f"must be a non-empty string, got {value!r}")
    return value


def name(where: Where, key: str, value: Any, valid: Iterable[T], what: str) -> T:
    choices = tuple(valid)
    if value not in choices:
        raise where.error(key, f"unknown {what} {value!r}; valid: "
                                f"{', '.join(map(str, choices)) or '(none)'}")
    return value
