"""Every decision at once: goal inference for all (kind, initial, final) and action
selection for all current states, with no Python loop over pairs."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from likeme.core.inference import CONFIDENT, IMPOSSIBLE, REASONS, check_tau, goal_from_likelihood

if TYPE_CHECKING:
    from likeme.core.domain import Domain
    from likeme.core.goals import GoalModel

__all__ = ["BatchDecision", "decide_all"]


@dataclass(frozen=True)
class BatchDecision:
    """Arrays of decisions; K kinds, S states, G goals, A actions, in domain order.

    Attributes:
        goal_posterior  (K, S_initial, S_final, G)  ``P(G | x_i, x_f)``
        goal            (K, S_initial, S_final) int, ``g_MAP``; -1 where no goal applies
        action          (K, S_initial, S_final, S_current) int, ``a_MAP``; -1 = no action
        p_success       (K, S_initial, S_final, S_current) predicted success of ``a_MAP``
        reason          (K, S_initial, S_final, S_current) int8 index into ``REASONS``
        action_posterior (K, S_current, G, A) ``P(A | X_i=current, G=g)``; index it with
                        ``goal`` (it does not depend on the demonstration otherwise)
    """

    domain: Domain
    tau: float
    goal_posterior: np.ndarray
    goal: np.ndarray
    action: np.ndarray
    p_success: np.ndarray
    reason: np.ndarray
    action_posterior: np.ndarray

    @property
    def ask_human(self) -> np.ndarray:
        """(K, S_initial, S_final, S_current) bool: anything but ``confident`` asks."""
        return self.reason != CONFIDENT

    @property
    def reasons(self) -> tuple[str, ...]:
        """Names of the ``reason`` codes."""
        return REASONS

    def at_initial(self, name: str) -> np.ndarray:
        """``(K, S, S)`` view of field ``name`` with current = initial (the paper's case)."""
        arr = getattr(self, name)
        return np.diagonal(arr, axis1=1, axis2=3).transpose(0, 2, 1)


def goal_likelihoods(gm: GoalModel) -> np.ndarray:
    """``(K, S_initial, S_final, G)``: ``Σ_a P(a | x_i, G) P(x_f | x_i, a)``, batched matmul."""
    lik = np.matmul(gm.action_given_goal_, gm.transitions.probs_)  # (K, S, G, S_final)
    return np.swapaxes(lik, -1, -2)


def decide_all(gm: GoalModel, *, tau: float = 0.5) -> BatchDecision:
    """Every (kind, initial, final, current) decision of ``gm`` at threshold ``tau``."""
    tau = check_tau(tau)
    n_kinds, n_states, n_goals = gm.plan_action_.shape
    final = np.arange(n_states)[None, None, :]
    post, goal = goal_from_likelihood(goal_likelihoods(gm), final, gm.fallback_goal_)

    # Plan tables over (kind, current, goal), padded with a "no goal" column at index G.
    def pad(table: np.ndarray, value: float) -> np.ndarray:
        return np.concatenate([table, np.full((n_kinds, n_states, 1), value, table.dtype)], -1)

    reachable = gm.reachable_
    act = pad(np.where(reachable, gm.plan_action_, -1), -1).ravel()
    psucc = pad(gm.plan_p_success_, 0.0).ravel()
    code = pad(gm.reason_codes(tau), IMPOSSIBLE).ravel()
    g = np.where(goal < 0, n_goals, goal)  # (K, S_i, S_f)
    kk = np.arange(n_kinds)[:, None, None, None]
    cc = np.arange(n_states)[None, None, None, :]
    flat = (kk * n_states + cc) * (n_goals + 1) + g[..., None]  # (K, S_i, S_f, S_c)
    return BatchDecision(
        domain=gm.domain, tau=tau, goal_posterior=post, goal=goal,
        action=act[flat], p_success=psucc[flat], reason=code[flat],
        action_posterior=gm.action_given_goal_)
