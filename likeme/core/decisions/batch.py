"""Every decision at once: goal inference for all (kind, initial, final) and action
selection for all current states, with no Python loop over pairs."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Literal, Protocol, overload

import numpy as np

from likeme.core.decisions.act_or_ask import REASONS, asks
from likeme.core.decisions.inference import goal_posterior

if TYPE_CHECKING:
    from likeme.core.domain import Domain

__all__ = ["BatchDecision", "PlanTables"]


class PlanTables(Protocol):
    """What a BatchDecision reads of the goal model that made it (``GoalModel``)."""

    domain: Domain
    fallback_post_: np.ndarray
    flat_base_initial_: np.ndarray
    flat_base_full_: np.ndarray


@dataclass(frozen=True)
class BatchDecision:
    """Arrays of decisions; K kinds, S states, G goals, A actions, in domain order.

    Computed at once:
        goal_likelihood (K, S_initial, S_final, G)  ``Σ_a P(a | x_i, G) P(x_f | x_i, a)``
        goal            (K, S_initial, S_final) int, ``g_MAP``; -1 where no goal applies
        plan_action     (K, S_current, G + 1) int, ``a_MAP`` per (current, goal); -1 = none;
                        the last column stands for "no goal"
        plan_p_success  (K, S_current, G + 1) predicted success of that action
        plan_reason     (K, S_current, G + 1) int8 index into ``REASONS``
        action_posterior (K, S_current, G, A) ``P(A | X_i=current, G=g)``
        plan_p_lower    (K, S_current, G + 1) lower credible bound of plan_p_success at
                        level ``confidence`` (None without a confidence)
    On first access:
        goal_posterior  (K, S_initial, S_final, G)  ``P(G | x_i, x_f)``
    and per decision (kind, initial, final, current):
        action, p_success, p_lower, reason, ask_human  (K, S_initial, S_final, S_current)
    and with current = initial (the paper's case): :meth:`at_initial`.
    """

    goals: PlanTables = field(repr=False)
    tau: float
    goal_likelihood: np.ndarray
    goal_total: np.ndarray = field(repr=False)
    goal: np.ndarray
    plan_action: np.ndarray
    plan_p_success: np.ndarray
    plan_reason: np.ndarray
    action_posterior: np.ndarray
    confidence: float | None = None
    plan_p_lower: np.ndarray | None = field(default=None, repr=False)

    @property
    def reasons(self) -> tuple[str, ...]:
        """Names of the ``reason`` codes."""
        return REASONS

    @property
    def domain(self) -> Domain:
        return self.goals.domain

    @cached_property
    def goal_posterior(self) -> np.ndarray:
        """(K, S_initial, S_final, G) ``P(G | x_i, x_f)``; an unexplained demonstration has
        posterior 1 on the goal aiming at its final state."""
        return goal_posterior(self.goal_likelihood, self.goal_total, self.goals.fallback_post_)

    @cached_property
    def _column(self) -> np.ndarray:  # (K, S_i, S_f) goal column of the padded plan tables
        return self.goal % self.plan_action.shape[-1]  # -1 ("no goal") -> the last column

    @cached_property
    def _flat_initial(self) -> np.ndarray:
        return self.goals.flat_base_initial_ + self._column

    def _gather(self, table: np.ndarray, *, at_initial: bool) -> np.ndarray:
        if at_initial:
            return table.reshape(-1)[self._flat_initial]
        return table.reshape(-1)[self.goals.flat_base_full_ + self._column[..., None]]

    @cached_property
    def action(self) -> np.ndarray:
        """(K, S_initial, S_final, S_current) int, -1 = no action."""
        return self._gather(self.plan_action, at_initial=False)

    @cached_property
    def p_success(self) -> np.ndarray:
        """(K, S_initial, S_final, S_current) predicted success."""
        return self._gather(self.plan_p_success, at_initial=False)

    @cached_property
    def p_lower(self) -> np.ndarray | None:
        """(K, S_initial, S_final, S_current) lower credible bound, None without confidence."""
        if self.plan_p_lower is None:
            return None
        return self._gather(self.plan_p_lower, at_initial=False)

    @cached_property
    def reason(self) -> np.ndarray:
        """(K, S_initial, S_final, S_current) int8 index into REASONS."""
        return self._gather(self.plan_reason, at_initial=False)

    @property
    def ask_human(self) -> np.ndarray:
        """(K, S_initial, S_final, S_current) bool: anything but ``confident`` asks."""
        return asks(self.reason)

    @overload
    def at_initial(self, name: Literal["action", "p_success", "reason", "ask_human"]
                   ) -> np.ndarray: ...

    @overload
    def at_initial(self, name: str) -> np.ndarray | None: ...

    def at_initial(self, name: str) -> np.ndarray | None:
        """``(K, S_initial, S_final)`` decision field ``name`` ("action", "p_success",
        "p_lower", "reason" or "ask_human") with the robot's object where the human's
        started ("p_lower" is None without a confidence)."""
        if name == "ask_human":
            return asks(self.at_initial("reason"))
        table = {"action": self.plan_action, "p_success": self.plan_p_success,
                 "p_lower": self.plan_p_lower, "reason": self.plan_reason}[name]
        return None if table is None else self._gather(table, at_initial=True)
