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
as good): the one act-or-ask rule (:func:`likeme.core.decisions.act_or_ask`) with the normalised
utility of acting in the place of the paper's success probability. At H = 1 with free
actions ``Q_1(s, a) = P(target | s, a)`` exactly, so the rule is the paper's ``p >= tau``
bit for bit. Along with the value, a gather over the chosen action's successors carries,
for the chosen policy, the probability of reaching the target by itself, of ending by
asking, and the expected number of actions.

A learned model has few successors per (state, action): the backup gathers over the
nonzero entries only (:class:`likeme.core.planning.kernel.Kernel`, built once per model), one goal
at a time so a goal's numbers are the same bits whether it is solved alone or with every
goal. Each step is then a fixed, small number of whole-array numpy calls, none per state or
action: the backup (with one step left, ``P(target | s, a)`` itself: the backup of the
target's indicator has one nonzero term, so it is those very bits), the best action
(``argmax``; one comparison tells whether some state has a tie, and only then the tie
rule runs), one gather over the chosen actions' entries for what the policy carries, and
the act-or-ask mask (:func:`likeme.core.decisions.act_or_ask.confident`); ``reach`` is one product
after the loop. From the third backup on, only the rows that may still be a state's best
are backed up (:mod:`likeme.core.planning.bounds`: upper bounds from how much W grew, the same
bits as backing up every row), which late in a long horizon is a few rows per state.
``benchmarks/planning.py`` times it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from likeme.core.decisions.act_or_ask import confident
from likeme.core.planning.bounds import Pruned
from likeme.core.planning.kernel import Kernel

__all__ = ["Tables", "solve", "first_max", "alive"]

_TIE_RTOL = 1e-12  # as likeme.core.decisions.inference: values this close are a tie
_V, _SELF, _ASK, _N = range(4)  # value, then what the policy's backup carries
_DONE = ((1.0,), (1.0,), (0.0,), (0.0,))  # at the target: value 1, reached by itself


def first_max(x: np.ndarray, base: np.ndarray | None = None) -> np.ndarray:
    """Index of the maximum of each row of ``x`` (n, m); values within a relative 1e-12 of
    it are ties and go to the earliest index (the same cut as the paper-rule code for
    x >= 0). ``base``: ``arange(n) * m`` (each row's flat start), if the caller has it."""
    base = np.arange(len(x)) * x.shape[1] if base is None else base
    top = x.take(x.argmax(axis=1) + base, mode="wrap")
    return (x >= _cut(top)[:, None]).argmax(axis=1)


def _cut(m: np.ndarray) -> np.ndarray:
    """The smallest value that ties with a maximum ``m``: ``m * (1 -+ 1e-12)``."""
    return m * np.where(m >= 0, 1.0 - _TIE_RTOL, 1.0 + _TIE_RTOL)


def _best(qv: np.ndarray, now: np.ndarray, best: np.ndarray, cut: np.ndarray,
          tie: np.ndarray, base: np.ndarray) -> bool:
    """The action of largest ``qv`` (n, A) in each row; ties (as :func:`first_max`) go to
    the largest ``now`` (>= 0), then to the earliest. ``best`` (n,) holds ``argmax`` and
    ``cut`` (n,) the tie cut of the maximum (:func:`_cut`); ``tie`` is an (n, A) bool
    buffer; ``base`` as :func:`first_max`'s. One comparison tells whether any row has a
    tie (without, ``argmax`` is the answer); if so, ``best`` is rewritten and the result
    True."""
    np.greater_equal(qv, cut[:, None], out=tie)
    if np.count_nonzero(tie) == len(best):
        return False
    best[:] = first_max(np.where(tie, now, -1.0), base)
    return True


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


def solve(kernel: Kernel, now: np.ndarray, step: np.ndarray, targets: np.ndarray,
          live: np.ndarray, kappa: np.ndarray, tau: float, horizon: int, *,
          prune: bool = True) -> Tables:
    """Backward induction for ``horizon`` steps. Goal first: ``now`` (G, K, S, A)
    ``P(target | s, a)`` of each goal's target, ``live`` (G, K, S) bool (not dead);
    ``step`` (K, S, S) one-step reachability as 0/1 floats, ``targets`` (G,) target state
    of each goal, ``kappa`` (A,) normalised action costs, ``tau`` the normalised ask
    utility. ``prune``: back up only the rows that may be best
    (:mod:`likeme.core.planning.bounds`; the same bits as backing up all, which False does).

    The (goal, kind, state) pairs are flat, goal first. Each step: the backup of every
    (state, action) (with one step left it is ``now``: the backup of the target's
    indicator has that one nonzero term, so these are its very bits), the best action, one
    gather over the chosen rows' nonzero entries alone for what the policy carries, the
    act-or-ask rule, and the step's tables written in place; ``reach`` is one product
    after the loop."""
    k, s, a, g = kernel.n_kinds, kernel.n_states, kernel.n_actions, len(targets)
    ks = k * s
    n = g * ks
    tgt: np.ndarray = np.zeros((g, k, s), dtype=bool)
    tgt[np.arange(g), :, targets] = True
    tgt, live, now = tgt.reshape(n), live.reshape(n), now.reshape(n, a)
    carried = np.empty((horizon, 4, n))  # value, P(self), P(ask), E[actions] of the policy
    # Where the policy does not act: the target is done (reached by itself), elsewhere it
    # asks (tau); entering a dead state fails (0): ``live`` zeroes what it passes on.
    carried[:] = np.where(tgt, _DONE, np.array([[tau], [0.0], [1.0], [0.0]]))
    acted = np.empty((horizon, 4, n))  # the same had it acted now (P(self): p_act)
    action = np.empty((horizon, n), dtype=np.intp)
    acts = np.empty((horizon, n), dtype=bool)
    ext = carried[0] * tgt  # W_0 and its carried numbers: 1 at the target only
    qv, tie = np.empty((n, a)), np.empty((n, a), dtype=bool)
    pruned = Pruned(kernel, kappa, g, live, prune=prune)
    base = np.arange(n) * a  # flat index of each pair's first action in qv
    idx, p, c = np.empty(n, dtype=np.intp), *kernel.buffers(n)
    if g > 1:  # the kernel's first row of each pair, and where its goal's pairs are in ext
        row0, col0 = np.tile(np.arange(ks) * a, g), np.repeat(np.arange(g) * ks, ks)[:, None]
    succ = np.empty((3, *c.shape))
    # acting needs P(self) > 0, and never at the target (there the task is done)
    floor = np.where(tgt, np.inf, 0.0)
    dead = not live.all()
    spare = np.empty((2, 4, n))  # W and its carried numbers, this step's and the last
    before, cut = ext, np.empty(n)  # the last step's W and tie cut (set before use)
    for h in range(horizon):
        x, best = acted[h], action[h]
        if h:
            pruned.backup(ext[_V], None if h == 1 else before[_V], qv, cut)
        else:
            np.subtract(now, kappa, out=qv)
        qv.argmax(axis=1, out=best)
        np.add(best, base, out=idx)
        qv.take(idx, out=x[_V], mode="wrap")
        cut = _cut(x[_V])
        if _best(qv, now, best, cut, tie, base):
            np.add(best, base, out=idx)
            qv.take(idx, out=x[_V], mode="wrap")
        if g > 1:
            np.add(best, row0, out=idx)
        kernel.rows(idx, out=(p, c))  # (n, width): the chosen rows' entries
        if g > 1:
            c += col0
        ext[_SELF:].take(c, axis=1, out=succ, mode="wrap")
        np.einsum("cnw,nw->cn", succ, p, out=x[_SELF:])
        x[_N] += 1.0  # acting adds one action to the expected count
        confident(x[_V], tau=tau, reachable=np.greater(x[_SELF], floor), out=acts[h])
        np.copyto(carried[h], x, where=acts[h])
        before = ext
        ext = np.multiply(carried[h], live, out=spare[h % 2]) if dead else carried[h]
    # reach: some action leads, in one step, to where P(self) > 0 with a step less
    positive = np.empty((horizon, n))
    positive[0] = tgt
    positive[1:] = (carried[:-1, _SELF] > 0) & live
    pos = positive.reshape(horizon, g, k, s).transpose(2, 3, 0, 1).reshape(k, s, horizon * g)
    reach = (np.matmul(step, pos) > 0).reshape(k, s, horizon, g).transpose(2, 0, 1, 3)
    tables = {"action": action, "acts": acts, "value": carried[:, _V],
              "p_self": carried[:, _SELF], "p_ask": carried[:, _ASK],
              "n_actions": carried[:, _N], "p_act": acted[:, _SELF]}
    tables = {f: _out(arr, g, k, s) for f, arr in tables.items()}
    tables["reach"] = np.ascontiguousarray(reach)
    for arr in tables.values():
        arr.setflags(write=False)
    return Tables(**tables)


def _out(x: np.ndarray, g: int, k: int, s: int) -> np.ndarray:
    """A table (H, G * K * S), goal first, as (H, K, S, G) (for one goal, a view)."""
    if g == 1:
        return x.reshape(len(x), k, s, 1)
    return np.ascontiguousarray(x.reshape(len(x), g, k, s).transpose(0, 2, 3, 1))
