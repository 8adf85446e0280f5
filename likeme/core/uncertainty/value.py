"""Value of information of more trials: which (kind, state, action) row to try next so that
the decisions the robot will have to make improve most (directed exploration).

A decision ``(kind, state, goal)`` picks, under the posterior, the action with the highest
mean success ``μ_a`` for the goal's target, or asks the human (worth ``tau``: the act-or-ask
rule acts iff ``max_a μ_a >= tau``). Its value is ``V = max(tau, max_a μ_a)``. ``m`` more
trials of row ``a`` reach the target ``x`` times, ``x ~ BetaBinomial(m, α, β)`` (the exact
predictive of the row's Beta marginal, see likeme.core.uncertainty.posterior), after which the mean
is ``(α + x) / (α + β + m)``; the expected value of that sample information is

    EVSI_m = E_x[max(best_other, (α + x) / (α + β + m))] - max(best_other, μ_a) >= 0,

``best_other = max(tau, max_{a' != a} μ_a')``. A row serves every goal of its (kind,
state): its value is the weighted sum over goals, which is exact (expectation is linear and
each goal's term depends only on that goal's marginal). One trial alone rarely changes a
decision (myopic value 0), so a row is scored by its best value per trial over the
look-aheads ``LOOKAHEADS`` (the KG(*) rule of Frazier and Powell) and wants that many trials.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from likeme.core.special import betaln, gammaln
from likeme.core.uncertainty.posterior import beta_mean

__all__ = ["LOOKAHEADS", "beta_fields", "row_values", "SCORE_DECIMALS", "betabinom_pmf",
           "best_lookahead"]

#: Look-ahead trial counts ``m`` tried for each row (KG*); 16 ~ the paper's 10 trials plus
#: room: a row that needs more gets them over several rounds.
LOOKAHEADS = (1, 2, 4, 8, 16)
#: Scores are rounded to this many decimals before ranking, so rounding noise of the float
#: sums never decides between two rows (ties go to the fewest trials, then domain order).
SCORE_DECIMALS = 12


def betabinom_pmf(m: int, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``(..., m + 1)`` pmf of BetaBinomial(m, a, b) for proper ``a, b > 0``."""
    x = np.arange(m + 1, dtype=np.float64)
    a, b = a[..., None], b[..., None]
    log_choose = gammaln(m + 1.0) - gammaln(x + 1.0) - gammaln(m - x + 1.0)
    pmf = np.exp(log_choose + betaln(a + x, b + m - x) - betaln(a, b))
    return pmf / pmf.sum(axis=-1, keepdims=True)  # exact up to the logs' rounding


def _best_other(mean: np.ndarray, tau: float) -> np.ndarray:
    """``(..., A)``: for each action the best value of the alternatives (other actions, ask)."""
    order = np.argsort(-mean, axis=-1, kind="stable")
    top = np.take_along_axis(mean, order[..., :1], axis=-1)
    second = (np.take_along_axis(mean, order[..., 1:2], axis=-1) if mean.shape[-1] > 1
              else np.full_like(top, -np.inf))
    is_top = np.arange(mean.shape[-1]) == order[..., :1]
    return np.maximum(np.where(is_top, second, top), tau)


def beta_fields(counts: np.ndarray, *, prior: float | np.ndarray, targets: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """Beta ``(α, β)`` of reaching each goal's target, ``(K, S, G, A)`` each, from counts
    ``(K, S, A, S)`` with pseudo-count ``prior`` (likeme.core.uncertainty.posterior): one number for
    every next state, or ``(K, S, A, S)`` pseudo-counts of each row's own Dirichlet (e.g.
    likeme.core.learning.aimed_prior)."""
    c = np.asarray(counts, dtype=np.float64)
    if np.ndim(prior) == 0:
        alpha = np.moveaxis(c[..., np.asarray(targets)], -1, -2) + prior
        beta = (c.sum(axis=-1) + prior * c.shape[-1])[:, :, None, :] - alpha
        return alpha, beta
    p = np.broadcast_to(np.asarray(prior, dtype=np.float64), c.shape)
    alpha = np.moveaxis((c + p)[..., np.asarray(targets)], -1, -2)
    beta = (c.sum(axis=-1) + p.sum(axis=-1))[:, :, None, :] - alpha
    return alpha, beta


def row_values(counts: np.ndarray, *, prior: float | np.ndarray, targets: np.ndarray, tau: float,
               weights: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """KG* score of every row and the look-ahead it wants.

    counts: ``(K, S, A, S)`` trials; prior: Dirichlet pseudo-count (> 0 gives every tried
    row a proper posterior; with 0 a row that always or never reached a target is certain);
    targets: ``(G,)`` target state of each goal; weights: ``(K, S, G)`` >= 0, how much each
    decision matters. Returns ``(score, m)``: ``(K, S, A)`` best EVSI per trial and the
    look-ahead attaining it (rows without a proper posterior score 0, m = 1).
    """
    c = np.asarray(counts, dtype=np.float64)
    alpha, beta = beta_fields(c, prior=prior, targets=targets)
    mean = beta_mean(alpha, beta)
    other = _best_other(mean, tau)
    now = np.maximum(mean - other, 0.0)  # E[max(o, μ')] - max(o, μ) = E[(μ'-o)+] - (μ-o)+
    proper = (alpha > 0) & (beta > 0)
    a, b = np.where(proper, alpha, 1.0), np.where(proper, beta, 1.0)
    w = np.asarray(weights, dtype=np.float64)[..., None]  # (K, S, G, 1)

    def per_trial(m: int) -> np.ndarray:  # (K, S, A)
        pmf = betabinom_pmf(m, a, b)
        after = (a[..., None] + np.arange(m + 1)) / (a + b + m)[..., None]
        gain = (pmf * np.maximum(after - other[..., None], 0.0)).sum(axis=-1) - now
        gain = np.where(proper, np.maximum(gain, 0.0), 0.0)
        return (w * gain).sum(axis=2) / m

    return best_lookahead(per_trial, c.shape[:3])


def best_lookahead(per_trial: Callable[[int], np.ndarray], shape: tuple[int, ...]
                   ) -> tuple[np.ndarray, np.ndarray]:
    """KG*: each row's best value per trial over ``LOOKAHEADS`` (``per_trial(m)``, of
    ``shape``, rounded to SCORE_DECIMALS) and the look-ahead attaining it (first best;
    1 where no look-ahead has any value)."""
    best = np.zeros(shape)
    want = np.ones(shape, dtype=np.int64)
    for m in LOOKAHEADS:
        score = np.round(per_trial(m), SCORE_DECIMALS)
        better = score > best
        best = np.where(better, score, best)
        want = np.where(better, m, want)
    return best, want
