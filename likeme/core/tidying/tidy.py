"""Finishing the job: the rule applied to every object on the table, each planned.

Given the rule (the MAP rule of :func:`likeme.core.tidying.rule_inference.rule_posterior`, or one
the person confirmed), every object the rule covers and that is not yet where the rule
wants it becomes a task: the planner's policy for its kind, from its current state, toward
the rule's target (asking the person is one of its actions). Objects are independent under
the model, so the expected utility of the whole job is the sum over tasks, whatever the
order; the robot still does the tasks in order of their expected utility, highest first
(the surest first: a table half tidied by the robot's own hand is more use to the person
than one where it started with the risky object), ties in scene order.

``p_complete`` is the probability that every object ends where the rule wants it: the
product over tasks of ``p_self + p_ask`` (asking always succeeds).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from likeme.core.domain import Domain
from likeme.core.learning.model import Model
from likeme.core.planning.costs import Costs
from likeme.core.planning.plan import Plan, Planner
from likeme.core.tidying.rules import RuleSet

__all__ = ["Task", "TidyPlan", "TidyPlanner"]


@dataclass(frozen=True)
class Task:
    """One object to bring where the rule wants it: ``name``, ``kind``, ``current``
    state, ``target`` state and the planner's ``plan`` for it."""

    name: str
    kind: str
    current: str
    target: str
    plan: Plan

    def to_dict(self) -> dict[str, Any]:
        p = self.plan
        return {"name": self.name, "kind": self.kind, "current": self.current,
                "target": self.target, "now": p.now, "reason": p.reason,
                "p_self": p.p_self, "p_ask": p.p_ask, "expected_actions": p.expected_actions,
                "expected_utility": p.expected_utility}


@dataclass(frozen=True)
class TidyPlan:
    """The job under ``rule``: ``tasks`` in the order the robot does them, ``satisfied``
    the names already fine (or not covered), ``expected_utility`` the sum over tasks,
    ``p_complete`` P(every object ends satisfying the rule), ``p_self`` P(the robot does
    it all by itself), ``asks`` how many tasks the policy hands to the person now."""

    rule: str
    tasks: tuple[Task, ...]
    satisfied: tuple[str, ...]
    expected_utility: float
    p_complete: float
    p_self: float
    asks: int

    def to_dict(self) -> dict[str, Any]:
        return {"rule": self.rule, "tasks": [t.to_dict() for t in self.tasks],
                "satisfied": list(self.satisfied), "expected_utility": self.expected_utility,
                "p_complete": self.p_complete, "p_self": self.p_self, "asks": self.asks}


def _state_goals(domain: Domain) -> Domain:
    """The same domain with one goal per state (a rule aims at states, not goals)."""
    return Domain(states=domain.states, actions=domain.actions, kinds=domain.kinds,
                  goals={s: s for s in domain.states}, start_states=domain.start_states,
                  mimic_table=domain.mimic_table)


class TidyPlanner:
    """Plans a tidy-up on a fitted model: one exact :class:`Planner` (solved once per
    costs, for every kind and target state) serves every object."""

    def __init__(self, model: Model, *, costs: Costs | None = None) -> None:
        self.model = model
        self.costs = costs
        domain = _state_goals(model.domain)
        self.planner_ = Planner(Model.from_counts(model.counts, domain,
                                                  model.transitions.prior))

    def plan(self, rules: RuleSet, rule: str, current: Mapping[str, tuple[str, str]]) -> TidyPlan:
        """The job under ``rule`` for objects ``current``: name -> (kind, state)."""
        costs = self.costs or Costs()
        tasks: list[tuple[float, int, Task]] = []
        satisfied: list[str] = []
        for j, (name, (kind, state)) in enumerate(current.items()):
            target = rules.target_of(rule, kind)
            if target is None or target == state:
                satisfied.append(name)
                continue
            plan = self.planner_.plan(kind=kind, current=state, goal=target, costs=costs)
            tasks.append((-plan.expected_utility, j, Task(name, kind, state, target, plan)))
        ordered = tuple(t for _, _, t in sorted(tasks, key=lambda x: (x[0], x[1])))
        p_complete = p_self = 1.0
        for t in ordered:
            p_complete *= t.plan.p_self + t.plan.p_ask
            p_self *= t.plan.p_self
        return TidyPlan(rule=rule, tasks=ordered, satisfied=tuple(satisfied),
                        expected_utility=sum(t.plan.expected_utility for t in ordered),
                        p_complete=p_complete, p_self=p_self,
                        asks=sum(t.plan.ask for t in ordered))
