"""The aimed prior: a Dirichlet belief that an action tends to reach the state it aims at,
as strongly as the exploration's own counts say (empirical Bayes).

A symmetric pseudo-count treats every action alike: after one failed trial, an action is
as likely to be one that never reaches the goal as one that mostly does, and a directed
exploration stops trying it. But an action of the domain *aims* somewhere: the trajectory
baseline's table (``Domain.mimic``: motion and final state -> action) names the final state
each action moves the object toward. The aimed prior of a row ``(kind, state, action)``
whose action aims at a state ``t`` other than ``state`` is

    Dirichlet(λ μ at t, λ (1 - μ) / (S - 1) at every other next state),

with ``μ`` the pooled rate at which such rows reached their aim (all kinds, states and
actions: Laplace's ``(hits + 1) / (trials + 2)``, never 0 or 1, so the prior stays proper)
and the strength ``λ`` the one of highest exact
Dirichlet-multinomial evidence of those rows' counts (likeme.core.learning.empirical_bayes, over
PRIOR_RANGE; the strongest when no row has two trials, as one trial's evidence does not
depend on it). Rows without an aim elsewhere keep the symmetric ``base``. When no aimed row
has a trial yet, every row keeps ``base``.

With ``stay=True`` (a directed exploration's belief), a row whose action aims at the state
the object is already in (e.g. moving it toward where it lies) joins a second pool, fitted
the same way on its own: ``Dirichlet(λ' μ' at the state itself, λ' (1 - μ') / (S - 1)
elsewhere)``. Under ``base`` alone such a row, after one trial that left the object where it
was, still looks as if it might reach another state a fifth of the time, and a directed
exploration keeps spending trials on it; the pool says how often such rows really stay.
A model's ``--prior aimed`` keeps ``stay=False``: its numbers are the ones measured in the
results page's executed check (docs/results.md).
"""

from __future__ import annotations

import numpy as np

from likeme.base.errors import DomainError
from likeme.core.domain import Domain
from likeme.core.learning.empirical_bayes import (
    PRIOR_RANGE,
    maximise_log,
    strength_log_evidence,
)

__all__ = ["AIMED", "aims", "aimed_pseudocounts"]

#: The value of a model's ``--prior`` or a directed exploration's ``--belief`` that asks for
#: the aimed prior.
AIMED = "aimed"


def aims(domain: Domain) -> np.ndarray:
    """``(A,)``: the state index each action aims at (the domain's mimic table), -1 for an
    action that mimics no motion toward any state."""
    d = domain
    out = np.full(len(d.actions), -1, dtype=np.int64)
    for motion in d.motions:
        for final in d.states:
            try:
                out[d.index("action", d.mimic(motion=motion, final=final))] = \
                    d.index("state", final)
            except DomainError:
                continue  # no action mimics this motion toward this state
    return out


def aimed_pseudocounts(counts: np.ndarray, aim: np.ndarray, *, base: float,
                       stay: bool = False) -> np.ndarray:
    """``(K, S, A, S)`` pseudo-counts of the aimed prior (see the module) for ``counts``
    ``(K, S, A, S)`` and ``aim`` ``(A,)`` from :func:`aims`; ``stay``: also pool the rows
    whose action aims at their own state."""
    c = np.asarray(counts, dtype=np.float64)
    elsewhere = np.zeros(c.shape, dtype=bool)
    here = np.zeros(c.shape, dtype=bool)
    for a, t in enumerate(np.asarray(aim)):
        if t >= 0:
            elsewhere[:, :, a, t] = True
            elsewhere[:, t, a, t] = False  # aiming at where it already is: no aim elsewhere
            here[:, t, a, t] = True
    out = np.full(c.shape, float(base))
    _fit_pool(c, elsewhere, out)
    if stay:
        _fit_pool(c, here, out)
    return out


def _fit_pool(c: np.ndarray, target: np.ndarray, out: np.ndarray) -> None:
    """Write into ``out`` the pseudo-counts of the rows with a ``target`` cell (``(K, S, A,
    S)`` bool, one per row at most): the pooled rate of reaching it, at the strength of
    highest evidence; rows keep ``out``'s values while the pool has no trial."""
    n_states = c.shape[-1]
    pooled = target.any(axis=-1)  # (K, S, A)
    trials = c.sum(axis=-1)[pooled].sum()
    if not trials:
        return
    mu = float((c[target].sum() + 1.0) / (trials + 2.0))
    shape = np.where(target, mu, (1.0 - mu) / (n_states - 1))[pooled]  # (R, S)
    rows = c[pooled]

    def evidence(strength: float | np.ndarray) -> np.ndarray:
        return strength_log_evidence(rows, shape, strength)

    # one trial per row says nothing about the strength (its evidence is the rate alone,
    # whatever λ): nothing speaks against pooling, so the pool is trusted fully
    flat = bool((rows.sum(axis=-1) <= 1).all())
    out[pooled] = (PRIOR_RANGE[1] if flat else maximise_log(evidence)) * shape
