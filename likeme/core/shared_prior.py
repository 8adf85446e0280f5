"""The shared prior: what the other kinds' trials say about a kind's rows (a hierarchical
Dirichlet over kinds, empirical Bayes).

Every kind's row ``(s, a)`` is a draw from a Dirichlet shared by the kinds,

    θ_{k,s,a} ~ Dirichlet(λ m^{(-k)}_{s,a}),

whose mean ``m^{(-k)}_{s,a}`` is what the *other* kinds' counts of the same state and
action say (optionally weighted by how alike the kinds are, ``similarity`` ``(K, K)``
with ``w_kk`` ignored):

    m^{(-k)}_{s,a,t} = (Σ_{j≠k} w_kj c_{j,s,a,t} + MEAN_PSEUDO)
                       / (Σ_{j≠k} w_kj n_{j,s,a} + S MEAN_PSEUDO),

and whose strength ``λ`` (pseudo-trials in all, one for the domain) is the one of highest
exact Dirichlet-multinomial evidence of every kind's own counts under the prior it gets,

    λ = argmax_λ Σ_k Σ_{(s,a) informed} log p(c_{k,s,a} | λ m^{(-k)}_{s,a}),

(likeme.core.empirical_bayes: gammaln, golden section on log λ over PRIOR_RANGE). So λ
measures how well one kind's trials predict another's: kinds that behave alike give a
strong prior (a new kind's first trials are then confirmations), kinds that differ a weak
one. A row is *informed* when some other kind with weight > 0 has a trial of its (s, a);
uninformed rows keep the symmetric ``base``. With no informed row that has a trial (e.g.
one kind only) λ is PRIOR_RANGE's largest when the other kinds have trials (nothing speaks
against them, as in likeme.core.aimed_prior) and every row keeps ``base`` when none do.

The posterior of every row is ``Dirichlet(c + λ m)``: exact, so the Beta marginals,
credible bounds, decisions, plans and the value of information work on it unchanged.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from likeme.core.empirical_bayes import PRIOR_RANGE, maximise_log, row_log_evidence
from likeme.core.errors import DataError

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


def shared_log_evidence(counts: np.ndarray, strength: float, *,
                        similarity: np.ndarray | None = None) -> float:
    """``Σ_k Σ_{informed (s,a)} log p(c_{k,s,a} | strength · m^{(-k)}_{s,a})`` of counts
    ``(K, S, A, S)`` (without the multinomial coefficients, which do not depend on it)."""
    mean, informed = kind_means(counts, similarity=similarity)
    c = np.asarray(counts, dtype=np.float64)
    return row_log_evidence(c[informed], float(strength) * mean[informed])


class SharedPrior:
    """The fitted shared prior of counts ``(K, S, A, S)``.

    Attributes after ``fit``: ``strength_`` λ (pseudo-trials, or None when no row is
    informed), ``mean_`` ``(K, S, A, S)``, ``informed_`` ``(K, S, A)`` bool.
    """

    def __init__(self, *, similarity: np.ndarray | None = None) -> None:
        self.similarity = similarity

    def fit(self, counts: np.ndarray) -> SharedPrior:
        c = np.asarray(counts, dtype=np.float64)
        self.mean_, self.informed_ = kind_means(c, similarity=self.similarity)
        self.strength_ = None
        if not self.informed_.any():
            return self
        rows, mean = c[self.informed_], self.mean_[self.informed_]
        if (rows.sum(axis=-1) <= 1).all():  # one trial a row says nothing about λ
            self.strength_ = PRIOR_RANGE[1]
            return self

        def evidence(strength: Any) -> Any:
            lam = np.atleast_1d(np.asarray(strength, dtype=np.float64))
            values = np.array([row_log_evidence(rows, v * mean) for v in lam])
            return values if np.ndim(strength) else values[0]

        self.strength_ = maximise_log(evidence)
        return self

    def pseudocounts(self, *, base: float | np.ndarray) -> np.ndarray:
        """``(K, S, A, S)``: ``λ m`` on informed rows, ``base`` (a number or an array of
        that shape) elsewhere."""
        out = np.array(np.broadcast_to(np.asarray(base, dtype=np.float64), self.mean_.shape))
        if self.strength_ is not None:
            out[self.informed_] = self.strength_ * self.mean_[self.informed_]
        return out


def fit_shared(counts: np.ndarray, *, similarity: np.ndarray | None = None) -> SharedPrior:
    """:class:`SharedPrior` fitted to ``counts`` ``(K, S, A, S)``."""
    return SharedPrior(similarity=similarity).fit(counts)


def shared_pseudocounts(counts: np.ndarray, *, base: float | np.ndarray,
                        similarity: np.ndarray | None = None) -> np.ndarray:
    """``(K, S, A, S)`` pseudo-counts of the shared prior fitted to ``counts``, ``base``
    on uninformed rows (see the module)."""
    return fit_shared(counts, similarity=similarity).pseudocounts(base=base)
