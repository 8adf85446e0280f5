"""Decisions (Algorithm 2) and the edge cases the issue decides."""

from __future__ import annotations

import math

import numpy as np
import pytest

from likeme.core import DataError, Domain, Model, UnknownNameError, decide, learn


@pytest.fixture(scope="module")
def gambit():
    return learn("gambit")


def test_paper_demonstration_asks_when_uncertain(gambit):
    d = decide(gambit, kind="pear", initial="right", final="left", tau=0.5)
    assert d.goal == "left" and d.current == "right"
    assert d.goal_posterior["left"] == max(d.goal_posterior.values())
    assert math.isclose(sum(d.goal_posterior.values()), 1.0)
    assert d.action == "push_left" and d.p_success == pytest.approx(0.4)
    assert d.ask_human and d.reason == "uncertain"
    d2 = decide(gambit, kind="pear", initial="right", final="left", tau=0.4)
    assert not d2.ask_human and d2.reason == "confident"  # p >= tau acts


def test_goal_based_action_differs_from_the_demonstrated_motion(gambit):
    # the human placed the pear; the robot cannot pick pears up, it pushes
    d = decide(gambit, kind="pear", initial="left", final="right")
    assert d.action == "push_right" and d.p_success == 1.0 and d.reason == "confident"


def test_unexplained_demonstration_takes_the_goal_of_its_final_state(gambit):
    d = decide(gambit, kind="pear", initial="off_table", final="left")
    assert d.goal == "left"
    assert d.goal_posterior == {"left": 1.0, "right": 0.0, "off_table": 0.0}
    assert d.action is None and d.p_success == 0.0 and d.reason == "impossible"
    assert d.ask_human and set(d.action_posterior.values()) == {0.0}
    assert d.to_dict()["action"] is None


def test_current_state_differs_from_the_demonstrations(gambit):
    d = decide(gambit, kind="chicken", initial="left", final="right", current="right")
    assert d.goal == "right" and d.current == "right"
    assert d.p_success == 1.0  # already there: an action that keeps it on the right
    off = decide(gambit, kind="chicken", initial="left", final="right", current="off_table")
    assert off.action is None and off.reason == "impossible"


def _two_state(counts_a, actions=("x", "y"), prior=0.0, goals=None):
    dom = Domain(states=["a", "b"], actions=list(actions), kinds=["k"], goals=goals or {})
    c = np.zeros(dom.shape, dtype=np.int64)
    for j, row in enumerate(counts_a):
        c[0, 0, j] = row
    c[0, 1, :, 1] = 5  # from b everything stays at b
    return Model.from_counts(c, dom, prior)


def test_unexplored_action_chosen_under_a_prior_is_flagged():
    model = _two_state([[10, 0], [0, 0]], prior=1.0)  # y never tried from a
    d = decide(model, kind="k", initial="a", final="b")
    assert d.action == "y" and d.p_success == pytest.approx(0.5)
    assert d.reason == "unexplored" and d.ask_human
    ml = decide(_two_state([[10, 0], [0, 0]]), kind="k", initial="a", final="b")
    assert ml.reason == "impossible" and ml.action is None  # prior 0: never silently uniform


def test_ties_go_to_the_earlier_name_in_domain_order():
    same = [[2, 3], [2, 3]]
    assert decide(_two_state(same), kind="k", initial="a", final="b").action == "x"
    assert decide(_two_state(same, actions=("y", "x")), kind="k", initial="a",
                  final="b").action == "y"
    goals = {"first": "b", "second": "b", "stay": "a"}
    d = decide(_two_state(same, goals=goals), kind="k", initial="a", final="b")
    assert d.goal == "first"
    assert d.goal_posterior["first"] == pytest.approx(d.goal_posterior["second"])


@pytest.mark.parametrize("tau", [-0.1, 1.5, float("nan"), "abc", None])
def test_tau_outside_unit_interval_is_an_error(gambit, tau):
    with pytest.raises(DataError, match="tau must be"):
        decide(gambit, kind="pear", initial="left", final="right", tau=tau)
    with pytest.raises(DataError, match="tau must be"):
        gambit.goals.decide_all(tau=tau)


def test_unknown_names(gambit):
    with pytest.raises(UnknownNameError, match="unknown state 'middle'; valid: left, right"):
        decide(gambit, kind="pear", initial="middle", final="left")
    with pytest.raises(UnknownNameError, match="unknown kind 'apple'"):
        decide(gambit, kind="apple", initial="left", final="right")


@pytest.mark.parametrize("final", ["left", "right", "off_table"])
def test_a_decision_is_the_dataclass_its_constructor_builds(gambit, final):
    """decide builds its result without the frozen ``__init__`` (for speed): it must be the
    very object the constructor makes, with every field and no other attribute."""
    from dataclasses import asdict, fields

    from likeme.core.decisions.decide import Decision

    d = decide(gambit, kind="lemon", initial="left", final=final, confidence=0.9)
    assert set(vars(d)) == {f.name for f in fields(Decision)}
    assert Decision(**asdict(d)) == d
