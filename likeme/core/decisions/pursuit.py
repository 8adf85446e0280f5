"""Goal inference over plans: where does the object end when the robot pursues a goal for
up to H steps with its own body? (Fig. 2d generalised from one action to H.)

The paper's ``P(x_f | x_i, G) = sum_a P(a | x_i, G) P(x_f | x_i, a)`` takes the one action
the robot would use for G, drawn by Bayes from ``P(A | x_i, X_f = target)``. Over H steps
the robot draws each action the same way, from "reach the target within the steps left"::

    reach_h(s, a) = sum_s' P(s' | s, a) r_{h-1}(s'),   r_0 = 1 at the target, else 0
    P_h(a | s, G) = reach_h(s, a) / sum_b reach_h(s, b)      (uniform prior on A)
    r_h(s)        = sum_a P_h(a | s, G) reach_h(s, a)        (1 at the target)

and stops when the object is at the target, when no action can reach it any more, or when
the steps are used up; the first action from ``x_i`` is always taken (the demonstration is
one motion from there), so at H = 1 this is the paper's likelihood. A demonstration that
crossed two regions in one motion is then explained by the goal the robot would reach in two
of its own steps.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from likeme.core.decisions.inference import goal_from_likelihood_1

if TYPE_CHECKING:
    from likeme.core.learning.model import Model

__all__ = ["pursuit_likelihood", "infer_goal"]


def _policy(probs: np.ndarray, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``P_h(a | s, G)`` (K, S, A, G) and ``r_h`` (K, S, G) from ``r_{h-1}`` (K, S, G)."""
    reach = np.matmul(probs, r[:, None])  # (K, S, A, S) @ (K, 1, S, G) -> (K, S, A, G)
    total = reach.sum(axis=2, keepdims=True)
    pol = reach / np.where(total > 0, total, 1.0)
    return pol, (pol * reach).sum(axis=2)


def pursuit_likelihood(probs: np.ndarray, targets: np.ndarray, horizon: int) -> np.ndarray:
    """``(K, S_initial, S_final, G)``: P(the object ends in x_f | it starts in x_i and the
    robot pursues G for up to ``horizon`` steps); all 0 where no action from x_i can reach
    G's target within the horizon (as the paper's)."""
    k, s, _, _ = probs.shape
    g = len(targets)
    onehot = np.zeros((s, g))
    onehot[targets, np.arange(g)] = 1.0
    r = np.broadcast_to(onehot, (k, s, g)).copy()
    eye = np.broadcast_to(np.eye(s)[None, None], (k, g, s, s))
    end = eye.copy()  # end[k, g, s, f]: P(ends in f | in s, h steps left), h = 0
    for h in range(1, horizon + 1):
        pol, r_new = _policy(probs, r)
        move = np.einsum("ksag,ksat->kgst", pol, probs)  # (K, G, S, S')
        after = move @ end  # one action, then the policy with h - 1 steps left
        if h == horizon:
            return np.moveaxis(after, 1, -1)  # (K, S_i, S_f, G)
        stops = (r_new <= 0) | (onehot[None] > 0)  # (K, S, G): hopeless, or at the target
        end = np.where(np.moveaxis(stops, -1, 1)[..., None], eye, after)
        r = np.where(onehot[None] > 0, 1.0, r_new)
    raise AssertionError("horizon >= 1")  # pragma: no cover (Costs validates it)


def infer_goal(model: Model, *, kind: str, initial: str, final: str,
               horizon: int = 1) -> tuple[dict[str, float], str | None]:
    """``P(G | x_i, x_f)`` over plans of up to ``horizon`` steps (uniform P(G)) and its MAP
    goal; at ``horizon = 1`` the paper's (Fig. 2d). A demonstration no goal explains takes
    the goal aiming at ``final`` (posterior 1), None if no goal aims there."""
    d = model.domain
    k, i, f = d.index("kind", kind), d.index("state", initial), d.index("state", final)
    if horizon == 1:  # the paper's: exactly the numbers of Algorithm 2's decide
        lik = model.goals.goal_likelihood(k, i, f).tolist()
    else:
        probs = model.transitions.probs_[k:k + 1]
        lik = pursuit_likelihood(probs, model.goals.targets_, horizon)[0, i, f].tolist()
    post, g = goal_from_likelihood_1(lik, f, model.goals.fallback_goal_)
    return dict(zip(d.goal_names, post, strict=True)), (d.goal_names[g] if g >= 0 else None)

