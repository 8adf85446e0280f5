"""The learned model as one discrete Bayesian network (the paper's Fig. 2), ready to write
in another tool's format.

Nodes and edges::

    kind ─┐          goal ─┐
          ├──> action <────┤ initial
    kind, initial, action ──> final

- ``kind``, ``initial``, ``goal``: uniform roots (posteriors given them do not depend on
  these priors; the goal prior is the paper's uniform ``P(G)``);
- ``action | kind, initial, goal``: ``P(A | X_i, G=g)`` (GoalModel.action_given_goal_);
- ``final | kind, initial, action``: ``P(X_f | X_i, A)`` per kind (TransitionModel.probs_).

A Bayesian network needs every CPT row to sum to 1, but likeme keeps an unexplored
``(initial, action)`` (``prior=0``) as an all-zero row, and a goal no action reaches gives an
all-zero ``P(A | X_i, G)`` row. Rather than invent numbers, such rows put probability 1 on
one extra state: ``action`` gains :data:`NO_ACTION` and ``final`` gains :data:`UNEXPLORED`
(only when needed). Every probability of a domain value is then exactly likeme's, so
posteriors such as ``P(goal | kind, initial, final)`` equal likeme's wherever the evidence
has positive probability.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from likeme.core import Model

__all__ = ["Cpt", "Network", "Variable", "model_network", "NO_ACTION", "UNEXPLORED",
           "KIND", "INITIAL", "GOAL", "ACTION", "FINAL"]

KIND, INITIAL, GOAL, ACTION, FINAL = "kind", "initial", "goal", "action", "final"
NO_ACTION = "_no_action"   # extra action: the goal is unreachable from this initial state
UNEXPLORED = "_unexplored"  # extra final state: (initial, action) never tried


@dataclass(frozen=True)
class Variable:
    """A discrete node: its ``name`` and its ``states`` in order."""

    name: str
    states: tuple[str, ...]


@dataclass(frozen=True)
class Cpt:
    """``P(child | parents)``; ``table`` has shape ``(*parent sizes, child size)``, in the
    parents' and states' order; every row (last axis) sums to 1."""

    child: str
    parents: tuple[str, ...]
    table: np.ndarray


@dataclass(frozen=True)
class Network:
    """Variables (roots first) and one CPT per variable, in the same order."""

    name: str
    variables: tuple[Variable, ...]
    cpts: tuple[Cpt, ...]

    def variable(self, name: str) -> Variable:
        return next(v for v in self.variables if v.name == name)


def _fresh(name: str, taken: tuple[str, ...]) -> str:
    """``name``, with underscores appended until no domain name equals it."""
    while name in taken:
        name += "_"
    return name


def _complete(rows: np.ndarray) -> tuple[np.ndarray, bool]:
    """``rows`` (..., n) with one more column that is 1 exactly where a row is all 0;
    and whether any row needed it."""
    empty = ~(rows > 0).any(axis=-1, keepdims=True)
    return np.concatenate([rows, empty.astype(float)], axis=-1), bool(empty.any())


def _uniform(n: int) -> np.ndarray:
    return np.full(n, 1.0 / n)


def model_network(model: Model, *, name: str = "likeme") -> Network:
    """The goal network of ``model`` (see the module docstring)."""
    d = model.domain
    agg, agg_extra = _complete(np.asarray(model.goals.action_given_goal_, dtype=float))
    probs = np.asarray(model.transitions.probs_, dtype=float)
    n_kinds, n_states, n_actions, _ = probs.shape
    if agg_extra:  # the extra action reaches no domain state
        probs = np.concatenate([probs, np.zeros((n_kinds, n_states, 1, n_states))], axis=2)
    fin, fin_extra = _complete(probs)
    actions = d.actions + ((_fresh(NO_ACTION, d.actions),) if agg_extra else ())
    finals = d.states + ((_fresh(UNEXPLORED, d.states),) if fin_extra else ())
    if not agg_extra:
        agg = agg[..., :n_actions]
    if not fin_extra:
        fin = fin[..., :n_states]
    variables = (Variable(KIND, d.kinds), Variable(INITIAL, d.states),
                 Variable(GOAL, d.goal_names), Variable(ACTION, actions),
                 Variable(FINAL, finals))
    cpts = (Cpt(KIND, (), _uniform(len(d.kinds))),
            Cpt(INITIAL, (), _uniform(n_states)),
            Cpt(GOAL, (), _uniform(len(d.goal_names))),
            Cpt(ACTION, (KIND, INITIAL, GOAL), agg),
            Cpt(FINAL, (KIND, INITIAL, ACTION), fin))
    return Network(name=name, variables=variables, cpts=cpts)
