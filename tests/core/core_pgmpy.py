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
