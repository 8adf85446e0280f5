"""Value of information for *correct* decisions: which row to try next so that the robot's
decisions are most likely right up to a tie (directed exploration, ``objective="correct"``).

A decision ``(kind, state, goal)`` chooses one of the actions, whose successes ``θ_a`` have
independent Beta posteriors (the rows' Dirichlet marginals, likeme.core.uncertainty.posterior), or
asks (worth ``tau``). A choice is *right up to the tie* ``δ`` when its worth is within ``δ`` of
the best worth ``max(tau, max_a θ_a)``:

    P(act a right) = P(θ_a >= tau - δ and θ_a >= θ_a' - δ for all a')
                   = ∫_{tau-δ}^1 f_a(x) Π_{a' != a} F_a'(x + δ) dx,
    P(ask right)   = Π_a F_a(tau + δ),

with ``f``, ``F`` the Beta densities and distribution functions (``scipy.special.betainc``,
exact). The integral is a midpoint sum over ``GRID`` cells whose masses ``F(x_j+1) -
F(x_j)`` are exact: its error is below one cell, 1/GRID, in ``x``. The decision's
value is the probability that its best choice is right, ``max_c P(c right)``; ``m`` more
trials of row ``a`` reach the goal's target ``x ~ BetaBinomial(m, α, β)`` times (exact),
and the value of that information is ``E_x[max_c P(c right | x)] - max_c P(c right) >= 0``
(the knowledge gradient of the 0-1 loss with an indifference zone ``δ``). As in
likeme.core.uncertainty.value, a row serves every goal of its (kind, state) (weighted sum) and is
scored by its best value per trial over the look-aheads ``LOOKAHEADS``.
"""

from __future__ import annotations

import numpy as np

from likeme.core.special import betainc
from likeme.core.uncertainty.value import best_lookahead, beta_fields, betabinom_pmf

__all__ = ["GRID", "DEFAULT_TIE", "p_right", "correct_values"]

#: Quadrature cells on [0, 1] for the integral over x (error below 1/GRID = 0.005 in x).
GRID = 200
#: Indifference zone δ [probability]: two choices whose worths differ by less are equally
#: good (one standard error of a 100-trial estimate at p = 0.5).
DEFAULT_TIE = 0.05
_TINY = 1e-9  # an improper Beta(0, b) or Beta(a, 0) is taken as (nearly) its point mass


def _cells() -> tuple[np.ndarray, np.ndarray]:
    edges = np.linspace(0.0, 1.0, GRID + 1)
    return edges, 0.5 * (edges[:-1] + edges[1:])


def _arms(a: np.ndarray, b: np.ndarray, tie: float) -> tuple[np.ndarray, np.ndarray,
                                                              np.ndarray]:
    """``(mass, shifted, mid)``: for Beta ``(a, b)`` of any shape ``(...)``, the ``(...,
    GRID)`` exact cell masses and ``F(x_j + δ)`` at the cell midpoints ``mid`` (GRID,).
    The distribution function is evaluated once per distinct ``(a, b)`` (counts repeat)."""
    edges, mid = _cells()
    a = np.maximum(np.asarray(a, float), _TINY)
    b = np.maximum(np.asarray(b, float), _TINY)
    pairs, inverse = np.unique(np.stack([a.ravel(), b.ravel()], axis=-1), axis=0,
                               return_inverse=True)
    ua, ub = pairs[:, :1], pairs[:, 1:]
    mass = np.diff(betainc(ua, ub, edges), axis=-1)[inverse.ravel()]
    shifted = betainc(ua, ub, np.minimum(mid + tie, 1.0))[inverse.ravel()]
    return (mass.reshape(*a.shape, GRID), shifted.reshape(*a.shape, GRID), mid)


def _excluding(values: np.ndarray, axis: int) -> np.ndarray:
    """Product over ``axis`` of every entry but the one at each position (no division)."""
    v = np.moveaxis(values, axis, 0)
    out = np.empty_like(v)
    for i in range(v.shape[0]):
        out[i] = np.prod(np.delete(v, i, axis=0), axis=0)
    return np.moveaxis(out, 0, axis)


def p_right(a: np.ndarray, b: np.ndarray, *, tau: float, tie: float = DEFAULT_TIE
            ) -> np.ndarray:
    """``(..., A + 1)``: P(choice right up to ``tie``) for acting with each of the ``A``
    actions (Beta ``(a, b)``: ``(..., A)``) and, last, for asking."""
    mass, shifted, mid = _arms(np.asarray(a, float), np.asarray(b, float), tie)
    cut = mid >= tau - tie
    act = (mass * cut * _excluding(shifted, -2)).sum(axis=-1)
    aa, bb = np.maximum(a, _TINY), np.maximum(b, _TINY)
    ask = np.prod(betainc(aa, bb, min(tau + tie, 1.0)), axis=-1)
    return np.concatenate([act, ask[..., None]], axis=-1)


def _gain(a: np.ndarray, b: np.ndarray, m: int, *, tau: float, tie: float) -> np.ndarray:
    """``(..., A)``: expected gain in ``max_c P(c right)`` from ``m`` more trials of each
    action, for decisions with Beta ``(a, b)`` of shape ``(..., A)``."""
    mass, shifted, mid = _arms(a, b, tie)  # (..., A, G)
    cut = mid >= tau - tie
    n_act = a.shape[-1]
    others = _excluding(shifted, -2)  # (..., A, G): Π over a' != a
    # Π over a'' not in {a, r}: (..., r, a, G); the a == r entries are unused.
    both = np.stack([_excluding(np.delete(shifted, r, axis=-2), -2) for r in range(n_act)],
                    axis=-3)  # (..., r, A-1, G)
    aa, bb = np.maximum(a, _TINY), np.maximum(b, _TINY)
    f_ask = betainc(aa, bb, min(tau + tie, 1.0))  # (..., A)
    ask_others = _excluding(f_ask, -1)  # (..., A)
    now = p_right(a, b, tau=tau, tie=tie).max(axis=-1)  # (...)
    x = np.arange(m + 1)
    a2 = a[..., :, None] + x  # (..., r, m+1)
    b2 = b[..., :, None] + m - x
    mass2, shifted2, _ = _arms(a2, b2, tie)  # (..., r, m+1, G)
    act_r = (mass2 * cut * others[..., :, None, :]).sum(axis=-1)  # (..., r, m+1)
    rest = []
    for r in range(n_act):
        idx = [j for j in range(n_act) if j != r]
        weight = mass[..., idx, :] * cut * both[..., r, :, :]  # (..., A-1, G)
        rest.append(np.einsum("...ag,...xg->...xa", weight, shifted2[..., r, :, :]))
    act_other = np.stack(rest, axis=-3)  # (..., r, m+1, A-1)
    ask = ask_others[..., None] * betainc(np.maximum(a2, _TINY), np.maximum(b2, _TINY),
                                          min(tau + tie, 1.0))  # (..., r, m+1)
    best = np.maximum(np.maximum(act_r, act_other.max(axis=-1)), ask)
    pmf = betabinom_pmf(m, np.maximum(a, _TINY), np.maximum(b, _TINY))  # (..., r, m+1)
    return np.maximum((pmf * best).sum(axis=-1) - now[..., None], 0.0)


def correct_values(counts: np.ndarray, *, prior: float | np.ndarray, targets: np.ndarray,
                   tau: float, weights: np.ndarray, tie: float = DEFAULT_TIE
                   ) -> tuple[np.ndarray, np.ndarray]:
    """KG* score of every row for right decisions and the look-ahead it wants: as
    likeme.core.uncertainty.value.row_values (same arguments and shapes) with the 0-1 loss of a
    decision up to ``tie`` instead of its expected success."""
    alpha, beta = beta_fields(counts, prior=prior, targets=targets)  # (K, S, G, A)
    w = np.asarray(weights, dtype=np.float64)
    live = np.argwhere(w > 0)  # only the decisions that matter are computed
    shape = alpha.shape[:2] + alpha.shape[3:]  # (K, S, A)
    if not live.size:
        return np.zeros(shape), np.ones(shape, dtype=np.int64)
    k, s, g = live.T

    def per_trial(m: int) -> np.ndarray:
        gain = _gain(alpha[k, s, g], beta[k, s, g], m, tau=tau, tie=tie)  # (D, A)
        total = np.zeros(shape)
        np.add.at(total, (k, s), w[k, s, g][:, None] * gain)
        return total / m

    return best_lookahead(per_trial, shape)
