"""The tidy plan: every covered object planned toward the rule's target, in order of
expected utility, with the job's completion probability."""

from __future__ import annotations

import pytest

from likeme.core.learning.model import learn
from likeme.core.planning.costs import Costs
from likeme.core.planning.plan import Planner
from likeme.core.tidying.rules import RuleSet
from likeme.core.tidying.tidy import TidyPlanner


@pytest.fixture(scope="module")
def model():
    return learn("gambit")


def test_every_covered_object_is_planned(model) -> None:
    d = model.domain
    pear, lemon, chicken = d.kinds
    a, b, out = d.states
    rules = RuleSet.from_dict(d, {"fruit_a": {"target": a, "kinds": [pear, lemon]}})
    costs = Costs.from_tau(0.5, horizon=2)
    current = {"p1": (pear, b), "l1": (lemon, a), "c1": (chicken, b), "l2": (lemon, out)}
    job = TidyPlanner(model, costs=costs).plan(rules, "fruit_a", current)
    assert sorted(job.satisfied) == ["c1", "l1"]  # chicken: not covered; l1: already there
    assert {t.name for t in job.tasks} == {"p1", "l2"}
    eus = [t.plan.expected_utility for t in job.tasks]
    assert eus == sorted(eus, reverse=True)
    ref = Planner(model)
    for t in job.tasks:
        direct = ref.plan(kind=t.kind, current=t.current, goal=t.target, costs=costs)
        assert t.plan.expected_utility == direct.expected_utility
        assert t.plan.now == direct.now
    off = next(t for t in job.tasks if t.name == "l2")
    assert off.plan.ask  # the robot cannot act on an object off the table
    p_complete = 1.0
    for t in job.tasks:
        p_complete *= t.plan.p_self + t.plan.p_ask
    assert job.p_complete == pytest.approx(p_complete)
    assert job.expected_utility == pytest.approx(sum(eus))
    assert job.asks == sum(t.plan.ask for t in job.tasks)


def test_a_tidy_table_has_nothing_to_do(model) -> None:
    d = model.domain
    rules = RuleSet.from_goals(d)
    current = {"x": (d.kinds[0], d.states[0]), "y": (d.kinds[1], d.states[0])}
    job = TidyPlanner(model).plan(rules, d.goal_names[0], current)
    assert job.tasks == () and job.p_complete == 1.0 and job.expected_utility == 0.0
