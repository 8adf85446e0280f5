"""Exact-inference helpers shared by the single and the batched decisions."""

from __future__ import annotations

import numpy as np

from likeme.base.errors import DataError

__all__ = [
    "check_tau", "argmax_first", "map_goal", "goal_posterior", "first_max",
    "goal_from_likelihood_1",
]

_TIE_RTOL = 1e-12  # values this close count as a tie (guards against rounding order)


def check_tau(tau: object, *, name: str = "tau") -> float:
    """The act-or-ask threshold as a float in [0, 1], or DataError naming it as ``name``
    (e.g. the command-line flag)."""
    try:
        t = float(tau)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise DataError(f"{name} must be a number in [0, 1], got {tau!r}") from None
    if not 0.0 <= t <= 1.0:  # also rejects NaN
        raise DataError(f"{name} must be in [0, 1], got {tau!r}")
    return t


def argmax_first(x: np.ndarray, axis: int = -1) -> np.ndarray:
    """Index of the maximum of non-negative ``x`` along ``axis``; values within a relative
    1e-12 of it count as ties and go to the earliest index."""
    m = x.max(axis=axis, keepdims=True)
    m *= 1.0 - _TIE_RTOL
    return (x >= m).argmax(axis=axis)


def map_goal(lik: np.ndarray, fallback_goal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """MAP goal ``(...)`` and the likelihood totals ``(..., 1)`` from goal likelihoods
    ``(..., n_goals)`` (uniform goal prior: the posterior's argmax is the likelihood's).

    Where every likelihood is 0 (no goal explains the demonstration), the goal is
    ``fallback_goal`` (the goal aiming at the observed final state, broadcast to
    ``lik.shape[:-1]``; -1 if no goal aims there).
    """
    total = lik.sum(axis=-1, keepdims=True)
    goal = argmax_first(lik)
    explained = total > 0
    if not explained.all():
        goal = np.where(explained[..., 0], goal, fallback_goal)
    return goal, total


def goal_posterior(lik: np.ndarray, total: np.ndarray, fallback_post: np.ndarray) -> np.ndarray:
    """``P(G | x_i, x_f)`` ``(..., n_goals)`` from the likelihoods and their totals; an
    unexplained demonstration gets ``fallback_post`` (one-hot on the fallback goal, or 0)."""
    explained = total > 0
    post = lik / np.where(explained, total, 1.0)
    if not explained.all():
        np.copyto(post, fallback_post, where=~explained)  # src broadcasts
    return post


# Scalar twins of the above for one decision (plain floats: no per-call numpy overhead).
def first_max(values: list[float]) -> int:
    """:func:`argmax_first` of a list."""
    cut = max(values) * (1.0 - _TIE_RTOL)
    return next(i for i, v in enumerate(values) if v >= cut)


def goal_from_likelihood_1(lik: list[float], final: int,
                           fallback: np.ndarray) -> tuple[list[float], int]:
    """:func:`map_goal` and :func:`goal_posterior` of one demonstration."""
    total = sum(lik)
    if total > 0:
        post = [v / total for v in lik]
        return post, first_max(post)
    g = int(fallback[final])
    return [float(j == g) for j in range(len(lik))], g
