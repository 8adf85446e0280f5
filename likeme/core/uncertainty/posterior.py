"""The model's own uncertainty: a Dirichlet posterior per transition row and the exact Beta
posterior of a success probability.

A row ``P(X_f | kind, state, action)`` learned from counts ``c`` (one per next state) with
the symmetric pseudo-count ``prior`` has the posterior ``Dirichlet(c + prior)``. The chance
of reaching one target state ``s`` is the row's ``θ_s``, whose marginal is exactly

    θ_s ~ Beta(a, b),  a = c_s + prior,  b = Σ_j (c_j + prior) - a.

Its mean ``a / (a + b)`` is the model's transition probability (today's numbers); the lower
credible bound at level ``confidence`` is the ``1 - confidence`` quantile, the inverse of
the regularised incomplete beta function (``scipy.special.betaincinv``). Degenerate
posteriors are point masses: ``a = 0`` (never reached, prior 0) is 0, ``b = 0`` (always
reached, prior 0) is 1, and a row with no trials and prior 0 (no posterior at all) is 0,
as its mean is.
"""

from __future__ import annotations

import numpy as np

from likeme.base.errors import DataError
from likeme.core.special import betaincinv

__all__ = ["check_confidence", "beta_params", "beta_mean", "beta_lower"]


def check_confidence(confidence: object, *, flag: str = "confidence") -> float | None:
    """``confidence`` as a float strictly inside (0, 1), None for None, or DataError naming
    ``flag``."""
    if confidence is None:
        return None
    try:
        c = float(confidence)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise DataError(f"{flag} must be a number in (0, 1), got {confidence!r}") from None
    if not 0.0 < c < 1.0:  # also rejects NaN
        raise DataError(f"{flag} must be strictly between 0 and 1, got {confidence!r}")
    return c


def beta_params(counts: np.ndarray, prior: float) -> tuple[np.ndarray, np.ndarray]:
    """Beta parameters ``(a, b)`` of every ``θ_s`` of every row.

    counts: ``(..., n_states)`` trial counts of next states; prior: pseudo-count >= 0.
    Returns two float arrays of the same shape: ``a = c_s + prior`` and ``b = the rest``.
    """
    c = np.asarray(counts, dtype=np.float64)
    a = c + prior
    b = a.sum(axis=-1, keepdims=True) - a
    return a, b


def beta_mean(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Posterior mean ``a / (a + b)``; 0 where there is no posterior (``a + b = 0``)."""
    total = a + b
    return np.where(total > 0, a / np.where(total > 0, total, 1.0), 0.0)


def beta_lower(a: np.ndarray, b: np.ndarray, confidence: float) -> np.ndarray:
    """Lower credible bound: ``x`` with ``P(θ <= x) = 1 - confidence`` under Beta(a, b).

    Point masses (``a = 0``: 0; ``b = 0 < a``: 1) and missing posteriors (0) are exact.
    """
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    proper = (a > 0) & (b > 0)
    q = np.full(np.broadcast(a, b).shape, 1.0 - confidence)
    inner = betaincinv(np.where(proper, a, 1.0), np.where(proper, b, 1.0), q)
    return np.where(proper, inner, np.where((a > 0) & (b == 0), 1.0, 0.0))
