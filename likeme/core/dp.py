"""Finite-horizon dynamic programming for act-or-ask, on arrays (the planner's engine).

Utilities are on the normalised scale where a failed task is 0 and the goal 1:
``u = (U + fail) / (reward + fail)``; asking is worth ``tau = 1 - ask / (reward + fail)``
and an action costs ``kappa = act / (reward + fail)``. With ``h`` steps left, in a state
``s`` that is not the target::

    Q_h(s, a) = -kappa(a) + sum_s' P(s' | s, a) W_{h-1}(s')
    V_h(s)    = Q_h(s, b) if the robot acts, else tau (it asks)
    W_h(s')   = 1 at the target, 0 where no action sequence reaches it (dead), else V_h(s')
    W_0       = 1 at the target, 0 elsewhere (the horizon is used up: the task failed)

``b`` is the action of largest ``Q_h``; among ties, the one most likely to reach the target
with this very step (so free actions never wait with a no-op before the move that gets
there), then the earliest in domain order; the robot acts
iff ``Q_h(s, b) >= tau`` and ``b`` can reach the target by itself (else asking is at least
as good): the one act-or-ask rule (:func:`likeme.core.act_or_ask`) with the normalised
utility of acting in the place of the paper's success probability. At H = 1 with free
actions ``Q_1(s, a) = P(target | s, a)`` exactly, so the rule is the paper's ``p >= tau``
bit for bit. Along with the value the same backup carries, for
the chosen policy, the probability of reaching the target by itself, of ending by asking,
and the expected number of actions.

A learned model has few successors per (state, action): the backup gathers over the
nonzero entries only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from likeme.core.act_or_ask import CONFIDENT, act_or_ask

__all__ = ["Kernel", "Tables", "solve", "first_max", "alive"]

_CHUNK = 1 << 21  # gathered entries per backup chunk (16 MiB of float64): bounds memory
_TIE_RTOL = 1e-12  # as likeme.core.inference: values this close are a tie
_V, _SELF, _ASK, _N = range(4)  # value, then what the policy's backup carries


@dataclass(frozen=True)
class Kernel:
    """``P(s' | s, a)`` of ``n_kinds`` kinds as padded sparse rows.

    ``data``/``cols`` (width, K * S * A): the nonzero entries of
    each row (kind, s, a) as columns of a fixed-width table (width = most successors of any
    row; padding has probability 0), ``cols`` indexing ``kind * S + s'``.
    """

    n_kinds: int
    n_states: int
    n_actions: int
    data: np.ndarray
    cols: np.ndarray

    @classmethod
    def from_probs(cls, probs: np.ndarray) -> Kernel:
        """From dense ``(n_kinds, n_states, n_actions, n_states)`` probabilities."""
        k, s, a, _ = probs.shape
        flat = probs.reshape(k * s * a, s)
        nz = flat > 0
        width = max(1, int(nz.sum(axis=1).max(initial=0)))
        order = np.argsort(~nz, axis=1, kind="stable")[:, :width]  # nonzero columns first
        data = np.take_along_axis(flat, order, axis=1)
        cols = order + (np.arange(k * s * a) // (s * a))[:, None] * s
        return cls(k, s, a, np.ascontiguousarray(data.T),
                   np.ascontiguousarray(cols.T.astype(np.intp)))

    def backup(self, w: np.ndarray) -> np.ndarray:
        """``sum_s' P(s' | s, a) w[kind, s', g]`` for every row: ``w`` (K, S, G) ->
        (K, S, A, G): a gather over the nonzero entries only, a few goals at a time (the
        same summation order for one goal or many: the same bits)."""
        k, s, a = self.n_kinds, self.n_states, self.n_actions
        n_g = w.shape[-1]
        wf = w.reshape(k * s, n_g)
        out = np.empty((k * s * a, n_g))
        step = max(1, _CHUNK // self.data.size)
        for g0 in range(0, n_g, step):
            part = np.take(wf[:, g0:g0 + step], self.cols, axis=0)  # (width, rows, goals)
            np.sum(self.data[:, :, None] * part, axis=0, out=out[:, g0:g0 + step])
        return out.reshape(k, s, a, n_g)


def first_max(x: np.ndarray, axis: int) -> np.ndarray:
    """Index of the maximum along ``axis``; values within a relative 1e-12 of it are ties
    and go to the earliest index (the same cut as the paper-rule code for x >= 0)."""
    m = x.max(axis=axis, keepdims=True)
    cut = np.where(m >= 0, m * (1.0 - _TIE_RTOL), m * (1.0 + _TIE_RTOL))
    return (x >= cut).argmax(axis=axis)


def _best(qv: np.ndarray, now: np.ndarray) -> np.ndarray:
    """The action of largest ``qv`` along axis 2; ties (as :func:`first_max`) go to the
    largest ``now``, then to the earliest."""
    m = qv.max(axis=2, keepdims=True)
    tie = qv >= np.where(m >= 0, m * (1.0 - _TIE_RTOL), m * (1.0 + _TIE_RTOL))
    return first_max(np.where(tie, now, -1.0), axis=2)


def alive(probs: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """``(n_kinds, n_states, n_goals)`` bool: some sequence of actions with nonzero
    probability leads from the state to the goal's target (the target itself is alive)."""
    step = (probs > 0).any(axis=2).astype(np.float64)  # (K, S, S) one-step reachability
    n = step.shape[-1]
    closure = np.minimum(step + np.eye(n), 1.0)
    for _ in range(max(1, int(np.ceil(np.log2(max(n, 2)))))):  # paths up to length n
        closure = np.minimum(closure @ closure, 1.0)
    return closure[:, :, targets] > 0


@dataclass(frozen=True)
class Tables:
    """The solved policy, per steps left ``h = 1..H`` (axis 0 index ``h - 1``), kind,
    state and goal: ``action`` (best own action), ``acts`` (the policy acts, else it asks
    or, at the target, is done), ``value`` (normalised), ``p_self`` (target reached by the
    robot itself), ``p_ask`` (the policy ends by asking), ``n_actions`` (expected own
    actions), ``p_act`` (``p_self`` if it acted now), ``reach`` (some action can reach the
    target by itself within h steps)."""

    action: np.ndarray
    acts: np.ndarray
    value: np.ndarray
    p_self: np.ndarray
    p_ask: np.ndarray
    n_actions: np.ndarray
    p_act: np.ndarray
    reach: np.ndarray


def solve(kernel: Kernel, probs: np.ndarray, step: np.ndarray, targets: np.ndarray,
          dead: np.ndarray, kappa: np.ndarray, tau: float, horizon: int) -> Tables:
    """Backward induction for ``horizon`` steps. ``probs`` (K, S, A, S) the same
    transitions dense, ``step`` (K, S, S) one-step reachability as 0/1 floats, ``targets``
    (G,) target state of each goal, ``dead`` (K, S, G) bool, ``kappa`` (A,) normalised
    action costs, ``tau`` the normalised ask utility."""
    k, s, g = kernel.n_kinds, kernel.n_states, len(targets)
    at_target = np.zeros((k, s, g), dtype=bool)
    at_target[:, targets, np.arange(g)] = True
    v = at_target.astype(np.float64)  # W_0: the value, then (self, ask, n) of the policy
    extra = np.zeros((k, s, 3, g))
    extra[:, :, _SELF - 1][at_target] = 1.0
    out: dict[str, list[np.ndarray]] = {f: [] for f in Tables.__dataclass_fields__}
    kk, ss = np.arange(k)[:, None, None], np.arange(s)[None, :, None]
    now = probs[..., targets]  # (K, S, A, G): P(target | s, a) in one step, the tie-break
    for _ in range(horizon):
        qv = kernel.backup(v) - kappa[None, None, :, None]  # (K, S, A, G)
        best = _best(qv, now)  # (K, S, G)
        val = np.take_along_axis(qv, best[:, :, None], axis=2)[:, :, 0]
        rows = probs[kk, ss, best].transpose(0, 2, 1, 3)  # (K, G, S, S') chosen actions' rows
        pick = np.matmul(rows, extra.transpose(0, 3, 1, 2)).transpose(0, 2, 3, 1)  # (K, S, 3, G)
        p_self = pick[:, :, _SELF - 1]
        reach = np.matmul(step, extra[:, :, _SELF - 1] > 0) > 0  # some action, P(self) > 0
        acts = act_or_ask(val, tau=tau, reachable=p_self > 0) == CONFIDENT
        nv = np.where(acts, val, tau)
        nx = np.stack([np.where(acts, p_self, 0.0), np.where(acts, pick[:, :, _ASK - 1], 1.0),
                       np.where(acts, 1.0 + pick[:, :, _N - 1], 0.0)], axis=2)
        nv[at_target] = 1.0
        nx[:, :, :, :][np.broadcast_to(at_target[:, :, None], nx.shape)] = 0.0
        nx[:, :, _SELF - 1][at_target] = 1.0
        for f, x in (("action", best), ("acts", acts & ~at_target), ("value", nv),
                     ("p_self", nx[:, :, 0]), ("p_ask", nx[:, :, 1]),
                     ("n_actions", nx[:, :, 2]), ("p_act", p_self), ("reach", reach)):
            out[f].append(x)
        v = np.where(dead, 0.0, nv)  # entering a dead state fails
        extra = np.where(dead[:, :, None], 0.0, nx)
    tables = {f: np.stack(x) for f, x in out.items()}
    for arr in tables.values():
        arr.setflags(write=False)
    return Tables(**tables)
