"""GoalModel: the goal-based graphical model (Fig. 2b-f, Algorithm 1 lines 7-12).

For a goal ``g`` with target state ``s``:

- ``P(A | X_i, G=g) = P(A | X_i, X_f=s)`` by Bayes with a uniform prior on ``A``
  (rows where no action reaches ``s`` are all 0);
- goal posterior (Fig. 2d) ``P(G | x_i, x_f) ∝ Σ_a P(a | x_i, G) P(x_f | x_i, a)`` with a
  uniform ``P(G)``;
  a demonstration no goal explains takes the goal whose target is ``x_f`` with posterior 1;
- action posterior (Fig. 2e) ``P(A | X_i=current, G=g_MAP)``; ``a_MAP`` its argmax;
- success (Fig. 2f) ``P(X_f = target(g_MAP) | current, a_MAP)``.

The network is tiny, so exact inference is plain enumeration in numpy; the tests prove it
equal to pgmpy's junction tree. Ties go to the earlier name in domain order.
"""

from __future__ import annotations

import numpy as np

from likeme.core.batch import BatchDecision, decide_all
from likeme.core.errors import DataError
from likeme.core.inference import argmax_first, goal_from_likelihood, reason_codes
from likeme.core.transitions import TransitionModel

__all__ = ["GoalModel"]

class GoalModel:
    """Goal inference and goal-based action selection from a fitted TransitionModel.

    Attributes:
        targets_            (n_goals,) int, target state of each goal
        action_given_goal_  (n_kinds, n_states, n_goals, n_actions) ``P(A | X_i, G=g)``
        reachable_          (n_kinds, n_states, n_goals) bool, some action can reach the target
        plan_action_        (n_kinds, n_states, n_goals) int, ``a_MAP`` from a current state
        plan_p_success_     (n_kinds, n_states, n_goals) ``P(X_f=target | current, a_MAP)``; 0 if
                            unreachable
        plan_explored_      (n_kinds, n_states, n_goals) bool, ``a_MAP`` was tried there
        fallback_goal_      (n_states,) int, first goal aiming at each state, -1 if none
    """

    def __init__(self, transitions: TransitionModel) -> None:
        if not hasattr(transitions, "probs_"):
            raise DataError("GoalModel needs a fitted TransitionModel")
        self.transitions = transitions
        self.domain = d = transitions.domain_
        probs = transitions.probs_
        self.targets_ = np.asarray(d.targets(), dtype=np.int64)
        reach = np.moveaxis(probs[..., self.targets_], -1, -2)  # (K, S, G, A)
        total = reach.sum(axis=-1, keepdims=True)
        self.reachable_ = total[..., 0] > 0
        self.action_given_goal_ = reach / np.where(total > 0, total, 1.0)
        a = argmax_first(reach)
        self.plan_action_ = a
        self.plan_p_success_ = np.where(
            self.reachable_, np.take_along_axis(reach, a[..., None], axis=-1)[..., 0], 0.0)
        explored = transitions.explored_  # (K, S, A)
        self.plan_explored_ = np.take_along_axis(explored[:, :, None, :], a[..., None], -1)[..., 0]
        fb = np.full(len(d.states), -1, dtype=np.int64)
        for g in range(len(self.targets_) - 1, -1, -1):
            fb[self.targets_[g]] = g
        self.fallback_goal_ = fb
        for arr in (self.action_given_goal_, self.plan_p_success_, self.plan_action_):
            arr.setflags(write=False)

    # ------------------------------------------------------------------ single queries
    def goal_likelihood(self, k: int, i: int, f: int) -> np.ndarray:
        """``Σ_a P(a | x_i, G) P(x_f | x_i, a)`` for every goal, ``(n_goals,)``."""
        return self.action_given_goal_[k, i] @ self.transitions.probs_[k, i, :, f]

    def goal_posterior(self, kind: str, initial: str, final: str) -> dict[str, float]:
        """``P(G | x_i, x_f)`` as goal -> probability (Fig. 2d)."""
        d = self.domain
        k, i, f = d.index("kind", kind), d.index("state", initial), d.index("state", final)
        post, _ = goal_from_likelihood(self.goal_likelihood(k, i, f), f, self.fallback_goal_)
        return dict(zip(d.goal_names, post.tolist(), strict=True))

    def reason_codes(self, tau: float) -> np.ndarray:
        """``(n_kinds, n_states, n_goals)`` int8 index into REASONS of each plan at ``tau``."""
        return reason_codes(self.reachable_, self.plan_explored_, self.plan_p_success_, tau)

    def decide_all(self, tau: float = 0.5) -> BatchDecision:
        """Every decision (kind, initial, final, current) at once, see :class:`BatchDecision`."""
        return decide_all(self, tau=tau)

    def __repr__(self) -> str:
        d = self.domain
        return (f"GoalModel(kinds={len(d.kinds)}, states={len(d.states)}, "
                f"actions={len(d.actions)}, goals={len(d.goals)})")
