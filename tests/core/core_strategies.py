"""Hypothesis strategies and independent oracles shared by the core tests."""

from __future__ import annotations

import itertools

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from likeme.core import Domain, Model


@st.composite
def models(draw, *, positive: bool = False, max_states: int = 4, max_actions: int = 4,
           max_count: int = 6, priors: tuple[float, ...] = (0.0, 0.0, 0.5, 2.0)) -> Model:
    """A random model: 2..max_states states, 1..max_actions actions, 1-2 kinds, default or
    random goals, counts 0..max_count (1..max_count if ``positive``), a prior of ``priors``
    (0 if ``positive``)."""
    n_s = draw(st.integers(2, max_states))
    n_a = draw(st.integers(1, max_actions))
    n_k = draw(st.integers(1, 2))
    states = [f"s{i}" for i in range(n_s)]
    goals = {}
    if draw(st.booleans()):
        targets = draw(st.lists(st.integers(0, n_s - 1), min_size=1, max_size=n_s + 1))
        goals = {f"g{j}": states[t] for j, t in enumerate(targets)}
    dom = Domain(states=states, actions=[f"a{i}" for i in range(n_a)],
                 kinds=[f"k{i}" for i in range(n_k)], goals=goals)
    counts = draw(arrays(np.int64, dom.shape,
                         elements=st.integers(1 if positive else 0, max_count)))
    prior = 0.0 if positive else draw(st.sampled_from(priors))
    return Model.from_counts(counts, dom, prior)


def first_max(values, tol=1e-9) -> int:
    m = max(values)
    return next(j for j, v in enumerate(values) if v >= m - tol)


def brute_joint(model: Model, k: int, i: int) -> dict[tuple[int, int, int], float]:
    """Enumerate the joint P(G=g, A=a, X_f=f | X_i=i) of the goal-based network for kind k,
    with uniform P(G), P(A | X_i, G=g) from Bayes on P(X_f=target(g) | X_i, A), uniform P(A)."""
    p = model.transitions.probs_
    d = model.domain
    targets = [d.states.index(s) for s in d.goals.values()]
    n_g, n_a, n_s = len(targets), len(d.actions), len(d.states)
    joint = {}
    for g, a, f in itertools.product(range(n_g), range(n_a), range(n_s)):
        z = sum(p[k, i, b, targets[g]] for b in range(n_a))
        p_a = p[k, i, a, targets[g]] / z if z > 0 else 0.0
        joint[g, a, f] = (1.0 / n_g) * p_a * p[k, i, a, f]
    return joint


def brute_goal_posterior(model: Model, k: int, i: int, f: int) -> list[float]:
    joint = brute_joint(model, k, i)
    n_g = len(model.domain.goals)
    lik = [sum(v for (g, _, ff), v in joint.items() if g == gg and ff == f) for gg in range(n_g)]
    z = sum(lik)
    return [v / z for v in lik] if z > 0 else [0.0] * n_g


def brute_action_posterior(model: Model, k: int, c: int, g: int) -> list[float]:
    """P(A | X_i=c, G=g) = Σ_f joint(g, a, f) / Σ_{a,f} joint(g, a, f)."""
    joint = brute_joint(model, k, c)
    n_a = len(model.domain.actions)
    m = [sum(v for (gg, a, _), v in joint.items() if gg == g and a == aa) for aa in range(n_a)]
    z = sum(m)
    return [v / z for v in m] if z > 0 else [0.0] * n_a
