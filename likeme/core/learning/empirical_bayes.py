"""Empirical Bayes: the Dirichlet pseudo-count the exploration's own counts support best.

Every tried row ``c`` (one count per next state, ``n = Σ c_s``) of a symmetric
``Dirichlet(α, ..., α)`` prior has the exact marginal likelihood (Dirichlet-multinomial)

    p(c | α) = Γ(Sα) / Γ(n + Sα) · Π_s Γ(c_s + α) / Γ(α)   (times the multinomial
    coefficient, which does not depend on α),

and rows are independent given α, so ``log p(counts | α)`` is the sum over rows
(``scipy.special.gammaln``). :func:`fit_prior` maximises it over ``α`` in
``PRIOR_RANGE``: a golden-section search on ``log α`` after a grid (the function of one
variable is evaluated exactly; the maximiser is found to ``TOLERANCE`` in ``log α``). The
fitted ``α`` is the pseudo-count ``--prior eb`` uses: rows that all behave nearly
deterministically give a small one (the estimates are trusted), rows that vary give a
larger one (10/10 is then not a certainty). One ``α`` is shared by every row (the model has
one pseudo-count).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, overload

import numpy as np

from likeme.base.errors import DataError
from likeme.core.special import gammaln

__all__ = ["PRIOR_RANGE", "TOLERANCE", "EB", "log_evidence", "row_evidences",
           "row_log_evidence", "strength_log_evidence", "fit_prior", "maximise_log",
           "golden_max", "resolve_prior"]

#: The pseudo-counts searched (per next state): below 1e-3 a prior is no prior, above 100
#: it outweighs a hundred trials per row.
PRIOR_RANGE = (1e-3, 100.0)
#: Precision of the maximiser in log α (relative 1e-6).
TOLERANCE = 1e-6
#: The ``--prior`` value that asks for the fitted pseudo-count.
EB = "eb"
_GRID = 61  # grid points over log PRIOR_RANGE before the refinement (10 per decade)


def _rows(counts: np.ndarray) -> np.ndarray:
    c = np.asarray(counts, dtype=np.float64)
    flat = c.reshape(-1, c.shape[-1])
    return flat[flat.sum(axis=-1) > 0]


def log_evidence(counts: np.ndarray, prior: float | np.ndarray) -> np.ndarray:
    """``log p(counts | α)`` of every tried row of ``counts`` (``(..., S)``), summed, for
    each ``α`` in ``prior`` (a scalar or an array; returns the same shape), without the
    multinomial coefficients (constant in α)."""
    rows = _rows(counts)
    alpha = np.asarray(prior, dtype=np.float64)
    a = alpha[..., None, None]
    s = rows.shape[-1]
    n = rows.sum(axis=-1)[:, None]
    per_row = (gammaln(s * a[..., 0]) - gammaln(n[:, 0] + s * a[..., 0])
               + (gammaln(rows + a) - gammaln(a)).sum(axis=-1))
    return per_row.sum(axis=-1)


def row_evidences(counts: np.ndarray, alpha: np.ndarray) -> np.ndarray:
    """``(..., R)``: ``log p(c | a)`` of each row ``c`` of ``counts`` ``(R, S)`` under its
    own Dirichlet pseudo-counts ``a`` of ``alpha`` ``(..., R, S)`` (> 0; the two broadcast),
    without the multinomial coefficients; an untried row's is 0."""
    c = np.asarray(counts, dtype=np.float64)
    a = np.asarray(alpha, dtype=np.float64)
    a0 = a.sum(axis=-1)
    return (gammaln(a0) - gammaln(c.sum(axis=-1) + a0)
            + (gammaln(c + a) - gammaln(a)).sum(axis=-1))


def row_log_evidence(counts: np.ndarray, alpha: np.ndarray) -> float:
    """``log p(counts | alpha)`` summed over the tried rows of ``counts`` ``(..., S)``, each
    row with its own Dirichlet pseudo-counts ``alpha`` (broadcast to ``counts``, > 0), without
    the multinomial coefficients."""
    c = np.asarray(counts, dtype=np.float64)
    per_row = row_evidences(c, np.broadcast_to(np.asarray(alpha, dtype=np.float64), c.shape))
    return float(per_row[c.sum(axis=-1) > 0].sum())


def strength_log_evidence(counts: np.ndarray, shape: np.ndarray, strength: Any) -> Any:
    """``row_log_evidence(counts, λ shape)`` for each ``λ`` in ``strength`` (a number, or
    an array (L,): the answer is a float or (L,)), all at once: the evidence of a
    Dirichlet's strength about a fixed ``shape`` (broadcast to ``counts`` ``(R, S)``)."""
    lam = np.atleast_1d(np.asarray(strength, dtype=np.float64))
    c = np.asarray(counts, dtype=np.float64)
    a = lam.reshape(-1, *(1,) * c.ndim) * np.broadcast_to(shape, c.shape)   # (L, R, S)
    per_row = row_evidences(c, a)                                           # (L, R)
    # each λ's rows summed on their own, as row_log_evidence sums them: the same floats
    values = np.array([float(row.sum()) for row in per_row[:, c.sum(axis=-1) > 0]])
    return values if np.ndim(strength) else values[0]


def fit_prior(counts: np.ndarray) -> float:
    """The symmetric pseudo-count in PRIOR_RANGE of highest marginal likelihood of
    ``counts`` ``(..., n_states)``; DataError when no row has a trial."""
    if not _rows(counts).size:
        raise DataError("--prior eb needs trials to fit the prior to; the counts have none")
    return maximise_log(lambda alpha: log_evidence(counts, alpha))


def maximise_log(evidence: Callable[[Any], Any]) -> float:
    """The ``x`` in PRIOR_RANGE maximising ``evidence(x)`` (vectorised over an array of
    ``x``): a grid of _GRID points on log x, then golden section to TOLERANCE."""
    lo, hi = (math.log(v) for v in PRIOR_RANGE)
    grid = np.linspace(lo, hi, _GRID)
    best = golden_max(lambda x: evidence(math.exp(x)), grid, evidence(np.exp(grid)),
                      tolerance=TOLERANCE)
    return float(math.exp(best))


def golden_max(f: Callable[[Any], Any], grid: np.ndarray, values: np.ndarray, *,
               tolerance: float) -> float:
    """The maximiser of ``f`` (of one number) near the best of ``values`` (``f`` on the
    increasing ``grid``): golden section between that point's two neighbours, to a bracket
    narrower than ``tolerance``; the bracket's midpoint."""
    i = int(np.argmax(values))
    a, b = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    ratio = (math.sqrt(5.0) - 1.0) / 2.0
    while b - a > tolerance:
        x1, x2 = b - ratio * (b - a), a + ratio * (b - a)
        if f(x1) >= f(x2):
            b = x2
        else:
            a = x1
    return 0.5 * (a + b)


@overload
def resolve_prior(prior: None, counts: np.ndarray) -> None: ...
@overload
def resolve_prior(prior: float | str, counts: np.ndarray) -> float | str: ...
@overload
def resolve_prior(prior: float | str | None, counts: np.ndarray) -> float | str | None: ...


def resolve_prior(prior: float | str | None, counts: np.ndarray) -> float | str | None:
    """``prior`` itself, or for ``EB`` the pseudo-count fitted to ``counts``: a number, a
    named prior other than ``EB`` (``"aimed"``, ``"shared"``: resolved by the model) as
    given, None as None."""
    return fit_prior(counts) if prior == EB else prior
