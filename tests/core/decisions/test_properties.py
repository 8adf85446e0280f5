"""Property tests: probabilities sum to 1, the vectorised answers equal brute-force
enumeration of the joint, and one decision equals the batched one."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from likeme.core import REASONS, decide
from tests.core.core_strategies import (
    brute_action_posterior,
    brute_goal_posterior,
    first_max,
    models,
)

FAST = settings(max_examples=60, deadline=None, derandomize=True)


@FAST
@given(models())
def test_probabilities_sum_to_one(model):
    tm, gm = model.transitions, model.goals
    rows = tm.probs_.sum(-1)
    proper = tm.explored_ | (model.prior > 0)
    np.testing.assert_allclose(rows[proper], 1.0)
    assert np.all(rows[~proper] == 0)  # unexplored, prior 0: no silent uniform
    agg = gm.action_given_goal_.sum(-1)
    np.testing.assert_allclose(agg[gm.reachable_], 1.0)
    assert np.all(agg[~gm.reachable_] == 0)
    batch = gm.decide_all(tau=0.5)
    post = batch.goal_posterior.sum(-1)
    has_goal = batch.goal >= 0
    np.testing.assert_allclose(post[has_goal], 1.0)
    assert np.all(post[~has_goal] == 0)
    assert np.all((batch.p_success >= 0) & (batch.p_success <= 1))
    assert not np.isnan(batch.goal_posterior).any()


@FAST
@given(models())
def test_vectorised_equals_brute_force(model):
    d, gm = model.domain, model.goals
    batch = gm.decide_all(tau=0.5)
    targets = [d.states.index(s) for s in d.goals.values()]
    for k in range(len(d.kinds)):
        for i in range(len(d.states)):
            for f in range(len(d.states)):
                want = brute_goal_posterior(model, k, i, f)
                if sum(want) > 0:
                    np.testing.assert_allclose(batch.goal_posterior[k, i, f], want, atol=1e-12)
                    assert batch.goal[k, i, f] == first_max(want)
                else:  # unexplained: the goal aiming at the final state, posterior 1
                    fb = targets.index(f) if f in targets else -1
                    assert batch.goal[k, i, f] == fb
            for g in range(len(targets)):
                want = brute_action_posterior(model, k, i, g)
                np.testing.assert_allclose(gm.action_given_goal_[k, i, g], want, atol=1e-12)


@FAST
@given(models(), st.sampled_from([0.0, 0.3, 0.5, 0.8, 1.0]))
def test_single_decision_equals_batch(model, tau):
    d = model.domain
    batch = model.goals.decide_all(tau=tau)
    for k, kind in enumerate(d.kinds):
        for i, si in enumerate(d.states):
            for f, sf in enumerate(d.states):
                for c, sc in enumerate(d.states):
                    x = decide(model, kind=kind, initial=si, final=sf, current=sc, tau=tau)
                    a = int(batch.action[k, i, f, c])
                    assert x.action == (None if a < 0 else d.actions[a])
                    assert x.reason == REASONS[batch.reason[k, i, f, c]]
                    assert x.ask_human == bool(batch.ask_human[k, i, f, c])
                    assert x.p_success == batch.p_success[k, i, f, c]
                    g = int(batch.goal[k, i, f])
                    assert x.goal == (None if g < 0 else d.goal_names[g])
                    np.testing.assert_allclose(list(x.goal_posterior.values()),
                                               batch.goal_posterior[k, i, f], atol=1e-12)
                    if x.action is None:
                        assert x.p_success == 0 and x.reason == "impossible"
                        assert sum(x.action_posterior.values()) == 0
                    else:
                        best = max(x.action_posterior.values())
                        assert x.action_posterior[x.action] >= best - 1e-12
                        assert (x.reason == "confident") == (not x.ask_human)
        for name in ("action", "p_success", "reason", "ask_human"):
            full = getattr(batch, name)
            diag = np.diagonal(full, axis1=1, axis2=3).transpose(0, 2, 1)
            np.testing.assert_array_equal(batch.at_initial(name), diag)
