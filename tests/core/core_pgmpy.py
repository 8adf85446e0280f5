"""The goal-based network of the paper (Fig. 2c) in pgmpy, as an independent oracle.

Nodes per object kind: G -> A <- X_i -> X_f <- A. Rows of P(A | X_i, G) that reach nothing
are filled uniform (pgmpy needs proper CPDs); callers only query evidence whose rows are
proper.
"""

from __future__ import annotations

import warnings

import numpy as np

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from pgmpy.factors.discrete import TabularCPD
    from pgmpy.inference import BeliefPropagation, VariableElimination
    from pgmpy.models import DiscreteBayesianNetwork

from likeme.core import Model
from likeme.core.tidying.rules import UNCOVERED, RuleSet
from likeme.core.tidying.scene import Scene


def network(model: Model, k: int) -> DiscreteBayesianNetwork:
    d = model.domain
    n_s, n_a, n_g = len(d.states), len(d.actions), len(d.goals)
    agg = np.array(model.goals.action_given_goal_[k])  # (S, G, A)
    agg[agg.sum(-1) == 0] = 1.0 / n_a
    probs = np.array(model.transitions.probs_[k])  # (S, A, S)
    probs[probs.sum(-1) == 0] = 1.0 / n_s
    bn = DiscreteBayesianNetwork([("G", "A"), ("Xi", "A"), ("Xi", "Xf"), ("A", "Xf")])
    bn.add_cpds(
        TabularCPD("G", n_g, np.full((n_g, 1), 1.0 / n_g)),
        TabularCPD("Xi", n_s, np.full((n_s, 1), 1.0 / n_s)),
        TabularCPD("A", n_a, agg.reshape(n_s * n_g, n_a).T, evidence=["Xi", "G"],
                   evidence_card=[n_s, n_g]),
        TabularCPD("Xf", n_s, probs.reshape(n_s * n_a, n_s).T, evidence=["Xi", "A"],
                   evidence_card=[n_s, n_a]),
    )
    bn.check_model()
    return bn


def engines(model: Model, k: int) -> dict[str, object]:
    bn = network(model, k)
    return {"BeliefPropagation": BeliefPropagation(bn), "VariableElimination":
            VariableElimination(bn)}


def query(engine, var: str, evidence: dict[str, int]) -> np.ndarray:
    return np.asarray(engine.query([var], evidence=evidence, show_progress=False).values)


def rule_posterior_pgmpy(model: Model, rules: RuleSet, scene: Scene) -> np.ndarray:
    """P(rule | scene) from the tidy-up human model as a pgmpy network R -> Act_n -> F_n
    (start states as given; Act_n is "stay", an action, or "stray"), by variable
    elimination: the oracle of likeme.core.tidying.rule_inference (tests and benchmarks/tidy.py)."""
    d = model.domain
    probs = model.transitions.probs_
    n_r, n_a, n_s = len(rules), len(d.actions), len(d.states)
    bn = DiscreteBayesianNetwork()
    bn.add_node("R")
    cpds = [TabularCPD("R", n_r, rules.prior.reshape(n_r, 1))]
    for n, (k, i) in enumerate(zip(scene.kinds, scene.initial, strict=True)):
        act = np.zeros((n_a + 2, n_r))
        for r in range(n_r):
            t = rules.targets[r, k]
            if t == UNCOVERED:
                act[0, r], act[-1, r] = 1 - rules.p_stray, rules.p_stray
            else:
                reach = probs[k, i, :, t]
                act[0, r] = 1 - rules.p_act
                act[1:-1, r] = rules.p_act * reach / reach.sum()
        out = np.zeros((n_s, n_a + 2))
        out[i, 0] = 1.0
        out[:, 1:-1] = probs[k, i].T
        out[:, -1] = 1.0 / n_s
        bn.add_edges_from([("R", f"A{n}"), (f"A{n}", f"F{n}")])
        cpds += [TabularCPD(f"A{n}", n_a + 2, act, evidence=["R"], evidence_card=[n_r]),
                 TabularCPD(f"F{n}", n_s, out, evidence=[f"A{n}"], evidence_card=[n_a + 2])]
    bn.add_cpds(*cpds)
    evidence = {f"F{n}": int(f) for n, f in enumerate(scene.final)}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        q = VariableElimination(bn).query(["R"], evidence=evidence, show_progress=False)
    return np.asarray(q.values)
