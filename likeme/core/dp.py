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
nonzero entries only (a padded table of them, built once per model), one goal at a time
so a goal's numbers are the same bits whether it is solved alone or with every goal.
Each step is then a fixed, small number of whole-array numpy calls, none per state or
action: the backup, the best action (``argmax``, with the tie rule only where some state
has a tie), a gather over the chosen actions' entries for what the policy carries, and
the act-or-ask rule; ``reach`` is one product after the loop. ``benchmarks/planning.py``
times it.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from likeme.core.act_or_ask import CONFIDENT, act_or_ask

__all__ = ["Kernel", "Tables", "solve", "first_max", "alive"]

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

    def backup(self, w: np.ndarray, *, out: np.ndarray | None = None) -> np.ndarray:
        """``sum_s' P(s' | s, a) w[kind, s', g]`` for every row: ``w`` (K, S, G) ->
        (K, S, A, G): a gather over the nonzero entries only, one goal at a time (the
        same summation for one goal or many: the same bits). ``out``: (G, K * S * A)."""
        k, s, a = self.n_kinds, self.n_states, self.n_actions
        n_g = w.shape[-1]
        wf = w.reshape(k * s, n_g)
        if out is None:
            out = np.empty((n_g, k * s * a))
        part = np.empty(self.cols.shape)
        for j in range(n_g):  # (cols are in range: no bounds check)
            np.take(np.ascontiguousarray(wf[:, j]), self.cols, out=part, mode="wrap")
            np.einsum("wr,wr->r", self.data, part, out=out[j])
        return out.T.reshape(k, s, a, n_g)

    def rows(self, index: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The nonzero entries of rows ``index`` (n,): probabilities and columns, each
        (n, width)."""
        return np.take(self.data_t, index, axis=0), np.take(self.cols_t, index, axis=0)

    @cached_property
    def data_t(self) -> np.ndarray:
        """``data`` row-major: (K * S * A, width)."""
        return np.ascontiguousarray(self.data.T)

    @cached_property
    def cols_t(self) -> np.ndarray:
        """``cols`` row-major: (K * S * A, width)."""
        return np.ascontiguousarray(self.cols.T)


def first_max(x: np.ndarray, axis: int) -> np.ndarray:
    """Index of the maximum along ``axis``; values within a relative 1e-12 of it are ties
    and go to the earliest index (the same cut as the paper-rule code for x >= 0)."""
    return _ties(x, axis).argmax(axis=axis)


def _ties(x: np.ndarray, axis: int) -> np.ndarray:
    """Where ``x`` is within a relative 1e-12 of its maximum along ``axis`` (any sign)."""
    m = x.max(axis=axis, keepdims=True)
    return x >= np.where(m >= 0, m * (1.0 - _TIE_RTOL), m * (1.0 + _TIE_RTOL))


def _best(qv: np.ndarray, now: np.ndarray) -> np.ndarray:
    """The action of largest ``qv`` along axis 1; ties (as :func:`first_max`) go to the
    largest ``now`` (>= 0, so its cut is ``m * (1 - 1e-12)``), then to the earliest.
    Where no (state, goal) has a tie, that is ``argmax``."""
    tie = _ties(qv, 1)
    if np.count_nonzero(tie) == qv.size // qv.shape[1]:
        return qv.argmax(axis=1)
    return first_max(np.where(tie, now, -1.0), 1)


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
    action costs, ``tau`` the normalised ask utility.

    Each step is one sparse backup of every (state, action) (:meth:`Kernel.backup`), the
    best action, and a gather over the chosen rows' nonzero entries alone for what the
    policy carries (reach by itself, ask, actions); (state, goal) pairs are flat, the
    tables are written in place, and ``reach`` is one product after the loop."""
    k, s, a, g = kernel.n_kinds, kernel.n_states, kernel.n_actions, len(targets)
    ks, n = k * s, k * s * g
    goal = np.tile(np.arange(g), ks)  # the goal of each flat (state, goal) pair
    tgt = np.zeros((ks, g), dtype=bool)
    tgt.reshape(k, s, g)[:, targets, np.arange(g)] = True
    tgt, dead = tgt.reshape(n), dead.reshape(n)
    action = np.empty((horizon, n), dtype=np.intp)
    acts_t = np.empty((horizon, n), dtype=bool)
    value, p_act = np.empty((horizon, n)), np.empty((horizon, n))
    carried = np.empty((horizon, 3, n))  # P(self), P(ask), E[actions] of the policy
    # Where the policy does not act: the target is done (value 1: reached), elsewhere it
    # asks (tau); entering a dead state fails (0). No policy acts in a dead state.
    rest_v = np.where(tgt, 1.0, tau)
    rest_x = np.where(tgt, [[1.0], [0.0], [0.0]], [[0.0], [1.0], [0.0]])
    v = tgt.astype(np.float64)  # W_0, then W_h
    ext = rest_x * tgt  # at the target only: reached by itself
    rest_v_in, rest_x_in = np.where(dead, 0.0, rest_v), np.where(dead, 0.0, rest_x)
    acting = np.array([[0.0], [0.0], [1.0]])  # acting adds one action to the expected count
    now = probs[..., targets].reshape(ks, a, g)  # P(target | s, a) in one step, the tie-break
    cost = np.asarray(kappa, dtype=np.float64)[None, :, None]
    row0 = np.repeat(np.arange(ks) * a, g)
    other = ~tgt
    buf = np.empty((g, ks * a))
    for h in range(horizon):
        qv = kernel.backup(v.reshape(k, s, g), out=buf).reshape(ks, a, g)
        qv -= cost
        best = _best(qv, now).reshape(n)
        rows = row0 + best
        val = np.take(qv, rows * g + goal)
        p, c = kernel.rows(rows)  # (n, width): the chosen rows' nonzero entries
        pick = np.einsum("cnw,nw->cn", np.take(ext, c * g + goal[:, None], axis=1), p)
        acts = act_or_ask(val, tau=tau, reachable=pick[_SELF - 1] > 0) == CONFIDENT
        acts &= other
        acted = pick + acting
        action[h], acts_t[h], p_act[h] = best, acts, pick[_SELF - 1]
        value[h], carried[h] = np.where(acts, val, rest_v), np.where(acts, acted, rest_x)
        v, ext = np.where(acts, val, rest_v_in), np.where(acts, acted, rest_x_in)
    # reach: some action leads, in one step, to where P(self) > 0 with a step less
    positive = np.empty((horizon, n))
    positive[0] = tgt
    positive[1:] = (carried[:-1, _SELF - 1] > 0) & ~dead
    pos = positive.reshape(horizon, k, s, g).transpose(1, 2, 0, 3).reshape(k, s, horizon * g)
    reach = (np.matmul(step, pos) > 0).reshape(k, s, horizon, g).transpose(2, 0, 1, 3)
    full = (horizon, k, s, g)
    tables = {"action": action.reshape(full), "acts": acts_t.reshape(full),
              "value": value.reshape(full), "p_self": carried[:, 0].reshape(full),
              "p_ask": carried[:, 1].reshape(full), "n_actions": carried[:, 2].reshape(full),
              "p_act": p_act.reshape(full), "reach": np.ascontiguousarray(reach)}
    for arr in tables.values():
        arr.setflags(write=False)
    return Tables(**tables)
