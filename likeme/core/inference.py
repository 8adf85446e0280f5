"""Exact-inference helpers shared by the single and the batched decisions."""

from __future__ import annotations

import numpy as np

from likeme.core.errors import DataError

__all__ = ["REASONS", "check_tau", "argmax_first", "goal_from_likelihood", "reason_codes"]

REASONS = ("confident", "uncertain", "impossible", "unexplored")
CONFIDENT, UNCERTAIN, IMPOSSIBLE, UNEXPLORED = range(4)
_TIE_RTOL = 1e-12  # values this close count as a tie (guards against rounding order)


def check_tau(tau: object) -> float:
    """The act-or-ask threshold as a float in [0, 1], or DataError."""
    try:
        t = float(tau)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise DataError(f"tau must be a number in [0, 1], got {tau!r}") from None
    if not 0.0 <= t <= 1.0:  # also rejects NaN
        raise DataError(f"tau must be in [0, 1], got {tau!r}")
    return t


def argmax_first(x: np.ndarray, axis: int = -1) -> np.ndarray:
    """Index of the maximum along ``axis``; near-equal values go to the earliest index."""
    m = np.max(x, axis=axis, keepdims=True)
    return np.argmax(x >= m - _TIE_RTOL * np.abs(m), axis=axis)


def goal_from_likelihood(lik: np.ndarray, final: np.ndarray | int,
                         fallback: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Goal posterior ``(..., n_goals)`` and MAP goal ``(...)`` from likelihoods ``(..., n_goals)``.

    Where every likelihood is 0, the goal is ``fallback[final]`` (the goal aiming at the
    observed final state) with posterior 1; -1 and an all-zero posterior if there is none.
    """
    total = lik.sum(axis=-1, keepdims=True)
    explained = total > 0
    post = lik / np.where(explained, total, 1.0)
    goal = np.where(explained[..., 0], argmax_first(post), fallback[final])
    n_goals = lik.shape[-1]
    onehot = (np.arange(n_goals) == goal[..., None]) & (goal[..., None] >= 0)
    post = np.where(explained, post, onehot.astype(float))
    return post, goal




def reason_codes(reachable: np.ndarray, explored: np.ndarray, p_success: np.ndarray,
                 tau: float) -> np.ndarray:
    """int8 index into REASONS (same shape as the inputs): impossible beats unexplored beats
    confident (p >= tau) / uncertain."""
    code = np.where(p_success >= tau, CONFIDENT, UNCERTAIN)
    code = np.where(explored, code, UNEXPLORED)
    return np.where(reachable, code, IMPOSSIBLE).astype(np.int8)
