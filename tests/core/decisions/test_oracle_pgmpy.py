"""The exact numpy inference equals pgmpy's junction tree (BeliefPropagation) and variable
elimination, on random domains and on the paper's robot data."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings

from likeme.core import decide, learn
from tests.core.core_pgmpy import engines, query
from tests.core.core_strategies import models


def _agree(model, k, initial_states, engine_names=("BeliefPropagation", "VariableElimination")):
    d, gm = model.domain, model.goals
    batch = gm.decide_all(tau=0.5)
    eng = engines(model, k)
    for name in engine_names:
        e = eng[name]
        for i in initial_states:
            for f in range(len(d.states)):
                if gm.goal_likelihood(k, i, f).sum() == 0:
                    continue  # no goal explains it: the fallback rule, not inference
                post = query(e, "G", {"Xi": i, "Xf": f})
                np.testing.assert_allclose(batch.goal_posterior[k, i, f], post, atol=1e-9)
                dec = decide(model, kind=d.kinds[k], initial=d.states[i], final=d.states[f])
                np.testing.assert_allclose(list(dec.goal_posterior.values()), post, atol=1e-9)
                g = int(batch.goal[k, i, f])
                assert post[g] >= post.max() - 1e-9
                if not gm.reachable_[k, i, g]:
                    continue
                act = query(e, "A", {"Xi": i, "G": g})
                np.testing.assert_allclose(list(dec.action_posterior.values()), act, atol=1e-9)
                a = d.actions.index(dec.action)
                assert act[a] >= act.max() - 1e-9
                # Algorithm 2 line 3 also conditions on X_f: same argmax when it is the target
                if int(gm.targets_[g]) == f:
                    act_f = query(e, "A", {"Xi": i, "Xf": f, "G": g})
                    assert act_f[a] >= act_f.max() - 1e-9
                xf = query(e, "Xf", {"Xi": i, "A": a})
                assert dec.p_success == pytest.approx(xf[gm.targets_[g]], abs=1e-9)


@settings(max_examples=15, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(models(positive=True, max_states=3, max_actions=3))
def test_random_domains_equal_pgmpy(model):
    for k in range(len(model.domain.kinds)):
        _agree(model, k, range(len(model.domain.states)))


def test_paper_data_equal_pgmpy():
    model = learn("gambit")
    starts = [model.domain.states.index(s) for s in model.domain.start_states]
    for k in range(len(model.domain.kinds)):
        _agree(model, k, starts)
