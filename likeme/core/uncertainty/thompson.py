"""Top-two allocation for directed exploration (``objective="thompson"``): trials go to the
actions that may still be the best of a decision that may still be wrong, in the shares
top-two Thompson sampling would give them (Russo 2016, "Simple Bayesian algorithms for
best arm identification"), computed exactly instead of sampled.

A decision ``(kind, state, goal)`` has one arm per action (success ``θ_a``, independent
Beta posteriors: the rows' Dirichlet marginals, likeme.core.uncertainty.posterior) and one for
asking (worth ``tau``). The probability that arm ``c`` is the best,

    π_a   = P(θ_a >= tau and θ_a >= θ_a' for all a') = ∫_tau^1 f_a(x) Π_{a'≠a} F_a'(x) dx,
    π_ask = Π_a F_a(tau),

is likeme.core.uncertainty.correct.p_right with no tie (the same exact-mass quadrature). Top-two
Thompson sampling takes the sampled best arm with probability ``TOP_TWO_BETA`` and else
re-samples until another arm is best (the challenger); the chance that it plays ``c`` is

    ψ_c = π_c (β + (1 - β) Σ_{j≠c} π_j / (1 - π_j)).

Unlike the knowledge gradient (likeme.core.uncertainty.value), ``ψ`` keeps trying an action whose
mean dropped after one bad trial as long as its posterior still gives it a fair chance of being
the best. Many decisions share the budget, so each one's ``ψ`` is weighted by how unsettled
it is: the probability ``1 - max_c P(c right up to DEFAULT_TIE)`` that its best choice is
wrong by more than the tie (likeme.core.uncertainty.correct), which also stops two actions of the
same worth from drawing trials forever. A row ``(kind, state, action)`` serves every goal of its
(kind, state): its score is ``Σ_g w_g (1 - max_c P_g(c right)) ψ_{g,a}`` (the ask arm's
share goes to no row). The scores are exact and deterministic: the choices depend only on
the counts.
"""

from __future__ import annotations

import numpy as np

from likeme.core.uncertainty.correct import DEFAULT_TIE, p_right
from likeme.core.uncertainty.value import SCORE_DECIMALS, beta_fields

__all__ = ["TOP_TWO_BETA", "best_probabilities", "top_two_shares", "thompson_values"]

#: Probability that top-two Thompson sampling plays its sampled best arm rather than the
#: challenger. Russo's default 1/2 is within a factor 2 of the optimal allocation whatever
#: the value; with several actions plus asking, the best arm's optimal share is nearer 1/4
#: to 1/3, and on the exploration study's development seeds (0-49) 1/4 decided best of
#: {0, 0.1, 0.25, 0.35, 0.5, 0.75} (docs/results.md, "Exploration": its figures on fresh seeds).
TOP_TWO_BETA = 0.25
_FLOOR = 1e-12  # keeps 1 - π_j > 0 when one arm is certain (its challengers get ~0)


def best_probabilities(a: np.ndarray, b: np.ndarray, *, tau: float) -> np.ndarray:
    """``(..., A + 1)``: the probability that each action (Beta ``(a, b)``, ``(..., A)``)
    and, last, asking is the best arm, normalised over the arms (quadrature rounding)."""
    pi = p_right(a, b, tau=tau, tie=0.0)
    return pi / np.maximum(pi.sum(axis=-1, keepdims=True), _FLOOR)


def top_two_shares(pi: np.ndarray, *, beta: float = TOP_TWO_BETA) -> np.ndarray:
    """``(..., C)``: the chance top-two Thompson sampling plays each arm, from the
    probabilities ``pi`` ``(..., C)`` that each arm is the best (summing to 1)."""
    pi = np.clip(np.asarray(pi, dtype=np.float64), 0.0, 1.0)
    odds = pi / np.maximum(1.0 - pi, _FLOOR)
    return pi * (beta + (1.0 - beta) * (odds.sum(axis=-1, keepdims=True) - odds))


def thompson_values(counts: np.ndarray, *, prior: float | np.ndarray, targets: np.ndarray,
                    tau: float, weights: np.ndarray, tie: float = DEFAULT_TIE,
                    beta: float = TOP_TWO_BETA) -> np.ndarray:
    """``(K, S, A)`` top-two score of every row (see the module); arguments and shapes as
    likeme.core.uncertainty.value.row_values."""
    alpha, bet = beta_fields(counts, prior=prior, targets=targets)  # (K, S, G, A)
    w = np.asarray(weights, dtype=np.float64)
    shape = alpha.shape[:2] + alpha.shape[3:]
    total = np.zeros(shape)
    live = np.argwhere(w > 0)  # only the decisions that matter are computed
    if not live.size:
        return total
    k, s, g = live.T
    a, b = alpha[k, s, g], bet[k, s, g]  # (D, A)
    pi = best_probabilities(a, b, tau=tau)  # (D, A + 1), ask last
    unsettled = 1.0 - p_right(a, b, tau=tau, tie=tie).max(axis=-1)  # (D,)
    share = top_two_shares(pi, beta=beta)[:, :-1]  # (D, A): the ask arm tries no row
    np.add.at(total, (k, s), (w[k, s, g] * np.maximum(unsettled, 0.0))[:, None] * share)
    return np.round(total, SCORE_DECIMALS)
