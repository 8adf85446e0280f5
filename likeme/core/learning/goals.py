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

from likeme.base.errors import DataError
from likeme.core.decisions.act_or_ask import act_or_ask
from likeme.core.decisions.batch import BatchDecision
from likeme.core.decisions.inference import (
    argmax_first,
    check_tau,
    goal_from_likelihood_1,
    map_goal,
)
from likeme.core.learning.transitions import TransitionModel
from likeme.core.uncertainty.posterior import beta_lower, check_confidence

__all__ = ["GoalModel"]


def _pad(table: np.ndarray, value: object) -> np.ndarray:
    """Append a "no goal" column along the last axis of a (K, S, G) table."""
    extra = np.full((*table.shape[:-1], 1), value, dtype=table.dtype)
    return np.concatenate([table, extra], axis=-1)


class GoalModel:
    """Goal inference and goal-based action selection from a fitted TransitionModel.

    Attributes:
        targets_            (n_goals,) int, target state of each goal
        action_given_goal_  (n_kinds, n_states, n_goals, n_actions) ``P(A | X_i, G=g)``
        reachable_          (n_kinds, n_states, n_goals) bool, some action can reach the target
        plan_action_        (n_kinds, n_states, n_goals) int, ``a_MAP`` from a current state;
                            -1 if unreachable
        plan_p_success_     (n_kinds, n_states, n_goals) ``P(X_f=target | current, a_MAP)``; 0 if
                            unreachable
        plan_explored_      (n_kinds, n_states, n_goals) bool, ``a_MAP`` was tried there
        plan_beta_          two (n_kinds, n_states, n_goals) float arrays ``(a, b)``: the exact
                            Beta posterior of ``plan_p_success_`` (its mean); 0, 0 if
                            unreachable (see likeme.core.uncertainty.posterior)
        fallback_goal_      (n_states,) int, first goal aiming at each state, -1 if none
        fallback_post_      (n_states, n_goals) one-hot of ``fallback_goal_`` (0 row if none)
    The ``*_padded_`` plan tables have one more goal column meaning "no goal"; the
    ``flat_base_*_`` offsets index them flat by (kind, current) for the batched gathers.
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
        self.plan_action_ = np.where(self.reachable_, a, -1)
        self.plan_p_success_ = np.where(
            self.reachable_, np.take_along_axis(reach, a[..., None], axis=-1)[..., 0], 0.0)
        explored = transitions.explored_  # (K, S, A)
        self.plan_beta_ = self._plan_beta(transitions, np.maximum(a, 0))
        self._lower: dict[float, np.ndarray] = {}  # confidence -> plan_p_lower
        self.plan_explored_ = np.take_along_axis(explored[:, :, None, :], a[..., None], -1)[..., 0]
        # Contiguous transposes for the batched goal likelihoods (K, S_i, S_f, G).
        self.probs_t_ = np.ascontiguousarray(np.swapaxes(probs, -1, -2))  # (K, S_i, S_f, A)
        self.action_given_goal_t_ = np.ascontiguousarray(
            np.swapaxes(self.action_given_goal_, -1, -2))  # (K, S_i, A, G)
        fb = np.full(len(d.states), -1, dtype=np.int64)
        for g in range(len(self.targets_) - 1, -1, -1):
            fb[self.targets_[g]] = g
        self.fallback_goal_ = fb
        self.fallback_post_ = ((np.arange(len(self.targets_)) == fb[:, None])
                               & (fb[:, None] >= 0)).astype(float)
        self.plan_action_padded_ = _pad(self.plan_action_, -1)
        self.plan_p_success_padded_ = _pad(self.plan_p_success_, 0.0)
        self.reachable_padded_ = _pad(self.reachable_, False)
        self.plan_explored_padded_ = _pad(self.plan_explored_, False)
        n_kinds, n_states, width = self.plan_action_padded_.shape
        kk = np.arange(n_kinds)[:, None, None]
        self.flat_base_initial_ = (kk * n_states + np.arange(n_states)[None, :, None]) * width
        self.flat_base_full_ = (kk[..., None] * n_states + np.arange(n_states)) * width
        for arr in (self.action_given_goal_, self.plan_p_success_, self.plan_action_,
                    self.plan_action_padded_, self.plan_p_success_padded_):
            arr.setflags(write=False)

    def _plan_beta(self, tm: TransitionModel, action: np.ndarray) -> tuple[np.ndarray,
                                                                           np.ndarray]:
        n_k, n_s, _ = action.shape
        rows = tm.counts_[np.arange(n_k)[:, None, None], np.arange(n_s)[None, :, None], action]
        if tm.pseudo_counts_ is None:
            counts = rows.astype(np.float64) + tm.prior  # (K, S, G, S_f): the plan action's row
        else:  # each row's own pseudo-counts (the aimed prior)
            counts = rows + tm.pseudo_counts_[np.arange(n_k)[:, None, None],
                                              np.arange(n_s)[None, :, None], action]
        a = np.take_along_axis(counts, self.targets_[None, None, :, None], axis=-1)[..., 0]
        b = counts.sum(axis=-1) - a
        zero = ~self.reachable_
        a[zero], b[zero] = 0.0, 0.0
        a.setflags(write=False)
        b.setflags(write=False)
        return a, b

    def plan_p_lower(self, confidence: float) -> np.ndarray:
        """``(n_kinds, n_states, n_goals)`` lower credible bound of ``plan_p_success_`` at
        level ``confidence`` in (0, 1) (0 where unreachable)."""
        c = check_confidence(confidence)
        if c is None:
            raise DataError("plan_p_lower needs a confidence in (0, 1), got None")
        if c not in self._lower:
            lower = beta_lower(*self.plan_beta_, c)
            lower.setflags(write=False)
            self._lower[c] = lower
        return self._lower[c]

    # ------------------------------------------------------------------ single queries
    def goal_likelihood(self, k: int, i: int, f: int) -> np.ndarray:
        """``Σ_a P(a | x_i, G) P(x_f | x_i, a)`` for every goal, ``(n_goals,)``."""
        return self.action_given_goal_[k, i] @ self.transitions.probs_[k, i, :, f]

    def goal_posterior(self, kind: str, initial: str, final: str) -> dict[str, float]:
        """``P(G | x_i, x_f)`` as goal -> probability (Fig. 2d)."""
        d = self.domain
        k, i, f = d.index("kind", kind), d.index("state", initial), d.index("state", final)
        lik = self.goal_likelihood(k, i, f).tolist()
        post, _ = goal_from_likelihood_1(lik, f, self.fallback_goal_)
        return dict(zip(d.goal_names, post, strict=True))

    def reason_codes(self, tau: float, *, padded: bool = False,
                     confidence: float | None = None) -> np.ndarray:
        """``(n_kinds, n_states, n_goals)`` int8 index into REASONS of each plan at ``tau``
        (``padded``: with the "no goal" column, always impossible); with ``confidence``
        a plan whose mean clears ``tau`` but whose lower bound does not is ``unsure``."""
        lower = None if confidence is None else self.plan_p_lower(confidence)
        if padded:
            tables = (self.plan_p_success_padded_, self.reachable_padded_,
                      self.plan_explored_padded_)
            lower = None if lower is None else _pad(lower, 0.0)
        else:
            tables = (self.plan_p_success_, self.reachable_, self.plan_explored_)
        p, reachable, explored = tables
        return act_or_ask(p, tau=tau, reachable=reachable, explored=explored,
                          lower=lower).astype(np.int8)

    def goal_likelihoods(self) -> np.ndarray:
        """``(K, S_initial, S_final, G)``: ``Σ_a P(a | x_i, G) P(x_f | x_i, a)``, batched."""
        return np.matmul(self.probs_t_, self.action_given_goal_t_)

    def decide_all(self, tau: float = 0.5, *, confidence: float | None = None) -> BatchDecision:
        """Every decision (kind, initial, final, current) at once, see :class:`BatchDecision`."""
        tau = check_tau(tau)
        confidence = check_confidence(confidence)
        lik = self.goal_likelihoods()
        goal, total = map_goal(lik, self.fallback_goal_)
        lower = None
        if confidence is not None:
            lower = _pad(self.plan_p_lower(confidence), 0.0)
        return BatchDecision(
            goals=self, tau=tau, goal_likelihood=lik, goal_total=total, goal=goal,
            plan_action=self.plan_action_padded_, plan_p_success=self.plan_p_success_padded_,
            plan_reason=self.reason_codes(tau, padded=True, confidence=confidence),
            action_posterior=self.action_given_goal_, confidence=confidence,
            plan_p_lower=lower)

    def __repr__(self) -> str:
        d = self.domain
        return (f"GoalModel(kinds={len(d.kinds)}, states={len(d.states)}, "
                f"actions={len(d.actions)}, goals={len(d.goals)})")

