"""The shared prior: what the other kinds' trials say about a kind's rows (a hierarchical
Dirichlet over kinds, empirical Bayes).

Every kind's row ``(s, a)`` is a draw from a Dirichlet shared by the kinds,

    θ_{k,s,a} ~ Dirichlet(λ m^{(-k)}_{s,a}),

whose mean ``m^{(-k)}_{s,a}`` is what the *other* kinds' counts of the same state and
action say (optionally weighted by how alike the kinds are, ``similarity`` ``(K, K)``
with ``w_kk`` ignored):

    m^{(-k)}_{s,a,t} = (Σ_{j≠k} w_kj c_{j,s,a,t} + MEAN_PSEUDO)
                       / (Σ_{j≠k} w_kj n_{j,s,a} + S MEAN_PSEUDO),

and whose strength ``λ_a`` (pseudo-trials in all, one per action: pooled over the kinds
and start states, as an action's physics is what the kinds share or not) is the one of
highest exact Dirichlet-multinomial evidence of every kind's own counts under the prior
it gets,

    λ_a = argmax_λ Σ_k Σ_{s: (s,a) informed} log p(c_{k,s,a} | λ m^{(-k)}_{s,a}),

(likeme.core.learning.empirical_bayes: gammaln, golden section on log λ over PRIOR_RANGE). So λ
measures how well one kind's trials predict another's: kinds that behave alike give a
strong prior (a new kind's first trials are then confirmations), kinds that differ a weak
one. (One strength for the whole domain decided the study's new kinds less well on the
seeds the choice was made on: 0.842 against 0.867 at 3 trials per row, seeds 0..9.) A
row is *informed* when some other kind with weight > 0 has a trial of its (s, a);
uninformed rows keep the symmetric ``base``. When an action's informed rows have at most
one trial each, the evidence does not depend on λ_a (one trial's predictive is the mean
whatever the strength): the data do not say how alike the kinds are, so the shared prior
stays out (λ_a is NaN and the action's rows keep ``base``; trusting the other kinds fully
there decided the whole table's early rounds badly).

The posterior of every row is ``Dirichlet(c + λ m)``: exact, so the Beta marginals,
credible bounds, decisions, plans and the value of information work on it unchanged.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from likeme.base.errors import DataError
from likeme.core.learning.empirical_bayes import (
    maximise_log,
    row_log_evidence,
    strength_log_evidence,
)

__all__ = ["SHARED", "MEAN_PSEUDO", "SharedPrior", "check_similarity", "kind_means",
           "shared_log_evidence", "fit_shared", "shared_pseudocounts"]

#: The ``--prior`` value that asks for the shared prior.
SHARED = "shared"
#: Pseudo-count per next state of the pooled mean (Jeffreys, 1/2): a next state no other
#: kind reached keeps a little mass, so the prior stays proper.
MEAN_PSEUDO = 0.5


def check_similarity(similarity: object, n_kinds: int) -> np.ndarray:
    """``(K, K)`` float weights >= 0 (None: all 1), or DataError."""
    if similarity is None:
        return np.ones((n_kinds, n_kinds))
    w = np.asarray(similarity, dtype=np.float64)
    if w.shape != (n_kinds, n_kinds) or not np.all(np.isfinite(w)) or np.any(w < 0):
        raise DataError(f"similarity must be a ({n_kinds}, {n_kinds}) table of finite "
                        f"weights >= 0, got shape {w.shape}")
    return w


def kind_means(counts: np.ndarray, *, similarity: np.ndarray | None = None
               ) -> tuple[np.ndarray, np.ndarray]:
    """``(mean (K, S, A, S), informed (K, S, A) bool)``: each kind's prior mean from the
    other kinds' counts ``(K, S, A, S)`` (see the module) and where any of them has a
    trial."""
    c = np.asarray(counts, dtype=np.float64)
    n_kinds, n_states = c.shape[0], c.shape[-1]
    w = check_similarity(similarity, n_kinds).copy()
    np.fill_diagonal(w, 0.0)
    pool = np.einsum("kj,jsat->ksat", w, c)
    tried = np.einsum("kj,jsa->ksa", (w > 0).astype(np.float64),
                      (c.sum(axis=-1) > 0).astype(np.float64)) > 0
    mean = (pool + MEAN_PSEUDO) / (pool.sum(axis=-1, keepdims=True) + n_states * MEAN_PSEUDO)
    return mean, tried


def shared_log_evidence(counts: np.ndarray, strength: float | np.ndarray, *,
                        similarity: np.ndarray | None = None) -> float:
    """``Σ_k Σ_{informed (s,a)} log p(c_{k,s,a} | λ_a m^{(-k)}_{s,a})`` of counts
    ``(K, S, A, S)``, ``strength`` λ one number or ``(A,)`` (without the multinomial
    coefficients, which do not depend on it)."""
    mean, informed = kind_means(counts, similarity=similarity)
    c = np.asarray(counts, dtype=np.float64)
    lam = np.broadcast_to(np.asarray(strength, dtype=np.float64), (c.shape[2],))
    alpha = lam[None, None, :, None] * mean
    return row_log_evidence(c[informed], alpha[informed])


class SharedPrior:
    """The fitted shared prior of counts ``(K, S, A, S)``.

    Attributes after ``fit``: ``strength_`` ``(A,)`` λ of each action [pseudo-trials]
    (NaN for an action no informed row with two trials or more has), ``mean_`` ``(K, S, A,
    S)``, ``informed_`` ``(K, S, A)`` bool, ``active_`` ``(K, S, A)`` bool: informed rows
    of actions with a strength (the rows the prior applies to).
    """

    def __init__(self, *, similarity: np.ndarray | None = None) -> None:
        self.similarity = similarity

    def fit(self, counts: np.ndarray) -> SharedPrior:
        c = np.asarray(counts, dtype=np.float64)
        self.mean_, self.informed_ = kind_means(c, similarity=self.similarity)
        self.strength_ = np.full(c.shape[2], np.nan)
        for a in range(c.shape[2]):
            mask = self.informed_[:, :, a]
            if mask.any():
                self.strength_[a] = _fit_strength(c[:, :, a][mask], self.mean_[:, :, a][mask])
        self.active_ = self.informed_ & np.isfinite(self.strength_)[None, None, :]
        return self

    def pseudocounts(self, *, base: float | np.ndarray) -> np.ndarray:
        """``(K, S, A, S)``: ``λ_a m`` on active rows, ``base`` (a number or an array of
        that shape) elsewhere."""
        out = np.array(np.broadcast_to(np.asarray(base, dtype=np.float64), self.mean_.shape))
        lam = np.broadcast_to(self.strength_[None, None, :, None], self.mean_.shape)
        where = np.broadcast_to(self.active_[..., None], self.mean_.shape)
        out[where] = (lam * self.mean_)[where]
        return out


def _fit_strength(rows: np.ndarray, mean: np.ndarray) -> float:
    """λ of highest evidence of ``rows`` ``(R, S)`` under ``Dirichlet(λ mean)``; NaN when no
    row has two trials (the evidence does not depend on λ)."""
    if (rows.sum(axis=-1) <= 1).all():
        return float("nan")

    def evidence(strength: Any) -> Any:
        return strength_log_evidence(rows, mean, strength)

    return maximise_log(evidence)


def fit_shared(counts: np.ndarray, *, similarity: np.ndarray | None = None) -> SharedPrior:
    """:class:`SharedPrior` fitted to ``counts`` ``(K, S, A, S)``."""
    return SharedPrior(similarity=similarity).fit(counts)


def shared_pseudocounts(counts: np.ndarray, *, base: float | np.ndarray,
                        similarity: np.ndarray | None = None) -> np.ndarray:
    """``(K, S, A, S)`` pseudo-counts of the shared prior fitted to ``counts``, ``base``
    on uninformed rows (see the module)."""
    return fit_shared(counts, similarity=similarity).pseudocounts(base=base)
