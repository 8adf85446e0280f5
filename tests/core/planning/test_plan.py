"""The planner: its value equals brute-force enumeration of every policy, and at H = 1 it is
Algorithm 2's decide bit for bit; policy evaluation is consistent; hand-checked numbers."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from likeme.core import Domain, Model, decide, learn
from likeme.core.planning.costs import Costs
from likeme.core.planning.plan import Planner, plan
from tests.core.core_strategies import models

FAST = settings(max_examples=40, deadline=None, derandomize=True)
ASK = -1

# Costs as (reward, ask, fail, act): dyadic and not, including tau = 0 and tau = 1.
COSTS = st.tuples(st.sampled_from([1.0, 2.0, 0.3, 5.0]), st.sampled_from([0.0, 0.25, 0.5, 0.7]),
                  st.sampled_from([0.0, 1.0, 0.4]), st.sampled_from([0.0, 0.05, 0.2]))


@st.composite
def sparse_models(draw, max_states=3, max_actions=2):
    """Mostly-zero counts: dead states (nothing reaches the target) and unexplored rows."""
    n_s, n_a = draw(st.integers(2, max_states)), draw(st.integers(1, max_actions))
    dom = Domain(states=[f"s{i}" for i in range(n_s)], actions=[f"a{i}" for i in range(n_a)],
                 kinds=["k0"])
    counts = draw(arrays(np.int64, dom.shape, elements=st.sampled_from([0, 0, 0, 1, 4])))
    return Model.from_counts(counts, dom, draw(st.sampled_from([0.0, 0.0, 0.5])))


def _costs(c, horizon, per_action=None):
    reward, ask, fail, act = c
    return Costs(reward=reward, ask=min(ask, reward + fail), fail=fail, act_default=act,
                 act=per_action or {}, horizon=horizon)


def _alive(p: np.ndarray, t: int) -> np.ndarray:
    """Plain search: states with a path of nonzero-probability transitions to t."""
    alive = {t}
    while True:
        new = {s for s in range(p.shape[0]) for a in range(p.shape[1])
               if any(p[s, a, j] > 0 for j in alive)} | alive
        if new == alive:
            return np.array([s in alive for s in range(p.shape[0])])
        alive = new


def _evaluate(p, t, alive, policy, costs, act_costs):
    """Expected utility from every start state of a Markov policy ``policy[h][s]`` (action or
    ASK), by pushing probability mass forward (an independent algorithm from the DP)."""
    n = p.shape[0]
    mass = np.eye(n)
    mass[t] = 0.0
    utility = np.where(np.arange(n) == t, costs.reward, 0.0)
    for h in range(costs.horizon, 0, -1):
        gain = np.zeros(n)
        move = np.zeros((n, n))
        for s in range(n):
            o = policy[h][s]
            if o == ASK:
                gain[s] = costs.reward - costs.ask
                continue
            row = p[s, o]
            gain[s] = (-act_costs[o] + row[t] * costs.reward
                       - (row[~alive].sum() + (1.0 - row.sum())) * costs.fail)
            keep = alive.copy()
            keep[t] = False
            move[s, keep] = row[keep]
        utility = utility + mass @ gain
        mass = mass @ move
    return utility - mass.sum(axis=1) * costs.fail


def _brute_best(p, t, costs, act_costs):
    n, n_a = p.shape[0], p.shape[1]
    alive = _alive(p, t)
    free = [s for s in range(n) if s != t]
    options = [ASK, *range(n_a)]
    best = np.full(n, -np.inf)
    for choice in itertools.product(options, repeat=len(free) * costs.horizon):
        policy = {h: dict.fromkeys(range(n), ASK) for h in range(1, costs.horizon + 1)}
        for j, o in enumerate(choice):
            policy[1 + j // len(free)][free[j % len(free)]] = o
        best = np.maximum(best, _evaluate(p, t, alive, policy, costs, act_costs))
    return best


@FAST
@given(st.one_of(models(max_states=3, max_actions=2), sparse_models()), COSTS,
       st.integers(1, 3), st.data())
def test_value_equals_brute_force_over_all_policies(model, c, horizon, data):
    d = model.domain
    costs = _costs(c, horizon, {d.actions[0]: data.draw(st.sampled_from([0.0, 0.1, 0.3]))})
    k = data.draw(st.integers(0, len(d.kinds) - 1))
    g = data.draw(st.integers(0, len(d.goals) - 1))
    t = d.targets()[g]
    act_costs = costs.action_costs(d.actions)
    want = _brute_best(model.transitions.probs_[k], t, costs, act_costs)
    planner = Planner(model)
    for s, state in enumerate(d.states):
        got = planner.plan(kind=d.kinds[k], current=state, goal=d.goal_names[g], costs=costs)
        if got.reason == "unexplored":  # prior > 0: the robot asks instead of the untried
            continue                    # action the optimum counts on (Algorithm 2's rule)
        assert got.expected_utility == pytest.approx(want[s], abs=1e-9)
        assert got.p_self + got.p_ask + got.p_fail == pytest.approx(1.0)
        assert 0 <= got.expected_actions <= horizon


@FAST
@given(models(), COSTS, st.data())
def test_one_step_equals_decide_bit_for_bit(model, c, data):
    reward, ask, fail, _ = c
    costs = _costs((reward, ask, fail, 0.0), 1)
    tau = 1 - costs.ask / (costs.reward + costs.fail)
    d = model.domain
    planner = Planner(model)
    k = data.draw(st.integers(0, len(d.kinds) - 1))
    for i, f, cur in itertools.product(d.states, repeat=3):
        x = decide(model, kind=d.kinds[k], initial=i, final=f, current=cur, tau=tau)
        if x.goal is None or d.goals[x.goal] == cur:
            continue  # no goal / already there: Algorithm 2 is not asked to act
        p = planner.plan(kind=d.kinds[k], current=cur, goal=x.goal, costs=costs)
        assert (p.action, p.ask, p.reason, p.p_act) == (x.action, x.ask_human, x.reason,
                                                          x.p_success)


def test_paper_domain_one_step_equals_decide_at_every_tau():
    model = learn("gambit")
    d = model.domain
    planner = Planner(model)
    for tau in (0.0, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0):
        for kind, i, f in itertools.product(d.kinds, d.start_states, d.states):
            if f == i:
                continue
            x = decide(model, kind=kind, initial=i, final=f, tau=tau)
            for costs in (Costs.from_tau(tau), Costs(reward=1.0, fail=1.0, ask=2 * (1 - tau))):
                p = planner.plan(kind=kind, current=i, goal=x.goal, costs=costs)
                assert (p.action, p.ask, p.reason, p.p_act) == (
                    x.action, x.ask_human, x.reason, x.p_success), (tau, kind, i, f)
                a, ask, code, p_act = planner.choose(d.index("kind", kind), d.index("state", i),
                                                     d.index("goal", x.goal), costs)
                assert (a < 0 or d.actions[a] == x.action, ask, p_act) == (True, x.ask_human,
                                                                           x.p_success)


def test_pear_right_to_left_over_three_steps_by_hand():
    # push_left moves the pear right -> left with p = 0.4, else it stays right.
    # tau = 1 - 0.6 / 2 = 0.7: one step left, asking (0.7) beats pushing (0.4);
    # two: 0.4 + 0.6 * 0.7 = 0.82 -> push; three: 0.4 + 0.6 * 0.82 = 0.892 -> push.
    costs = Costs(reward=1.0, ask=0.6, fail=1.0, horizon=3)
    p = plan(learn("gambit"), kind="pear", current="right", goal="left", costs=costs)
    assert p.now == "push_left" and p.reason == "confident"
    assert p.expected_utility == pytest.approx(0.892 * 2 - 1)
    assert p.p_self == pytest.approx(0.4 + 0.6 * 0.4)
    assert p.p_ask == pytest.approx(0.36) and p.p_fail == pytest.approx(0.0)
    assert p.expected_actions == pytest.approx(1.6)
    steps = [p.policy[h][1].do for h in range(3)]  # state "right", 1..3 steps left
    assert steps == ["ask", "act", "act"]
    assert p.policy[0][0].do == "done" and p.policy[2][2].reason == "impossible"


def test_done_impossible_and_per_action_costs():
    model = learn("gambit")
    assert plan(model, kind="pear", current="left", goal="left").now == "done"
    off = plan(model, kind="pear", current="off_table", goal="left",
               costs=Costs(horizon=4))
    assert off.ask and off.reason == "impossible" and off.action is None
    # A place costing more than its edge in success makes the robot push instead.
    d = model.domain
    cheap = plan(model, kind="lemon", current="left", goal="right")
    assert cheap.action == "place_right"
    dear = plan(model, kind="lemon", current="left", goal="right",
                costs=Costs(ask=1.0, fail=1.0, act={"place_right": 0.9}))
    assert dear.action != "place_right" and dear.action in d.actions


def test_all_goals_at_once_equal_one_at_a_time():
    model = learn("gambit")
    planner = Planner(model)
    costs = Costs(reward=2.0, ask=0.9, fail=1.0, act_default=0.05, horizon=4)
    full = planner.tables(costs)
    for k in range(3):
        for g in range(3):
            one = planner.tables(costs, kind=k, goal=g)
            np.testing.assert_array_equal(one.value[:, 0, :, 0], full.value[:, k, :, g])
            np.testing.assert_array_equal(one.action[:, 0, :, 0], full.action[:, k, :, g])


def test_paper_domain_two_steps_equal_brute_force():
    model = learn("gambit")  # off_table is dead for left and right: entering it fails
    d = model.domain
    costs = Costs(reward=1.0, ask=0.5, fail=1.0, act={"place_left": 0.1}, horizon=2)
    planner = Planner(model)
    for k, g in itertools.product(range(3), range(3)):
        want = _brute_best(model.transitions.probs_[k], d.targets()[g], costs,
                           costs.action_costs(d.actions))
        got = [planner.plan(kind=d.kinds[k], current=s, goal=d.goal_names[g],
                            costs=costs).expected_utility for s in d.states]
        np.testing.assert_allclose(got, want, atol=1e-12)
