"""The Beta and gamma functions the uncertainty and learning rooms use, from scipy.special.

Each is scipy.special's own function, imported on its first call rather than with the
core: importing scipy.special takes about a quarter of a second of start-up, about half
of ``import likeme``, and most commands (and every exploration worker) never call it.
Arguments broadcast as numpy's ufuncs do; the answers are scipy's, unchanged.
"""

from __future__ import annotations

from functools import cache
from types import ModuleType
from typing import Any

__all__ = ["betainc", "betaincinv", "betaln", "gammaln"]


@cache
def _special() -> ModuleType:
    """scipy.special, imported on the first call (then a cache lookup: the functions are
    called hundreds of thousands of times by the evidence maximisations)."""
    import scipy.special

    return scipy.special


def betainc(a: Any, b: Any, x: Any) -> Any:
    """The regularised incomplete beta function I_x(a, b) (``scipy.special.betainc``)."""
    return _special().betainc(a, b, x)


def betaincinv(a: Any, b: Any, y: Any) -> Any:
    """Its inverse in x: I_x(a, b) = y (``scipy.special.betaincinv``)."""
    return _special().betaincinv(a, b, y)


def betaln(a: Any, b: Any) -> Any:
    """log |B(a, b)| (``scipy.special.betaln``)."""
    return _special().betaln(a, b)


def gammaln(x: Any) -> Any:
    """log |Gamma(x)| (``scipy.special.gammaln``)."""
    return _special().gammaln(x)
