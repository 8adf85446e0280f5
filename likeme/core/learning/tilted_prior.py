"""The tilted shared prior: the shared prior across kinds (likeme.core.learning.shared_prior)
with one kind-by-motion effect, a *tilt*, fitted to the kind's own counts (empirical Bayes).

The shared prior gives kind ``k``'s row ``(s, a)`` the mean ``m = m^{(-k)}_{s,a}`` of the
other kinds. A kind may be better or worse than the others at a whole motion (a light,
soft object may be placed more easily than the others say, whatever the start and aim).
For every kind ``k`` and motion ``u`` one number ``δ_{k,u}`` [logits] tilts the mean of
each of the kind's rows whose action has motion ``u`` and aims at a state ``t`` other than
``s`` (likeme.core.learning.aimed_prior.aims):

    m'_t = m_t e^δ / Z,    m'_x = m_x / Z  (x ≠ t),    Z = 1 + m_t (e^δ - 1),

so ``logit m'_t = logit m_t + δ`` and the other next states keep their proportions (an
exponential tilt: a mean of 0 or 1 at ``t`` stays so, no logit is taken). ``δ_{k,u}``
maximises the exact Dirichlet-multinomial evidence of the kind's own counts of those rows
under ``Dirichlet(λ_a m')``, ``λ_a`` the shared prior's strength, plus the log density of
a weak Gaussian prior on ``δ`` (DELTA_SCALE): with all of a few trials reaching the aim
the evidence alone grows without bound as ``δ -> ∞``. One trial of a row is enough to
inform ``δ`` (its predictive is the tilted mean). ``δ = 0`` is the shared prior itself,
bit for bit; rows the shared prior does not apply to, and rows of no motion or aimed at
their own state, are never tilted.

The posterior of every row is ``Dirichlet(c + λ_a m')``: exact given the prior, so the
Beta marginals, credible bounds, decisions and the value of information work unchanged.
"""

from __future__ import annotations

import numpy as np

from likeme.base.errors import DomainError
from likeme.core.domain import Domain
from likeme.core.learning.empirical_bayes import golden_max, row_evidences
from likeme.core.learning.shared_prior import fit_shared

__all__ = ["SHARED_TILT", "DELTA_SCALE", "DELTA_RANGE", "action_motions", "tilt_mean",
           "TiltedPrior", "fit_tilted", "tilted_pseudocounts"]

#: The ``--prior`` / ``--belief`` value that asks for the tilted shared prior.
SHARED_TILT = "shared-tilt"
#: Standard deviation of the Gaussian prior on a tilt [logits]: 2 logits is a factor of
#: e^2 ≈ 7.4 in the odds of reaching the aim; the paper's kinds differ from each other's
#: pooled rates by up to about 3 logits (a place action 0.07 for one kind, 0.62 and more
#: for the others), so the prior allows such effects and stops a tilt from running off to
#: certainty on three lucky trials.
DELTA_SCALE = 2.0
#: The tilts searched, -DELTA_RANGE..DELTA_RANGE [logits]: 5 standard deviations of the
#: prior, an odds factor of e^10 ≈ 2e4, beyond which no few trials could push a tilt.
DELTA_RANGE = 10.0
_GRID = 81  # grid points over the range before the refinement (a step of 1/4 logit; 0 is one)
_TOLERANCE = 1e-6  # precision of the maximiser [logits]


def action_motions(domain: Domain) -> np.ndarray:
    """``(A,)``: the index in ``domain.motions`` of each action's motion (the domain's mimic
    table), -1 for an action that mimics no motion."""
    d = domain
    out = np.full(len(d.actions), -1, dtype=np.int64)
    for u, motion in enumerate(d.motions):
        for final in d.states:
            try:
                out[d.index("action", d.mimic(motion=motion, final=final))] = u
            except DomainError:
                continue  # no action mimics this motion toward this state
    return out


def tilt_mean(mean: np.ndarray, aim: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """``(..., R, S)`` means ``mean`` ``(R, S)`` tilted at column ``aim`` ``(R,)`` of each
    row by ``delta`` ``(..., R)`` [logits] (see the module). ``delta = 0`` returns
    ``mean``'s values exactly."""
    d = np.asarray(delta, dtype=np.float64)
    rows = np.arange(len(aim))
    at = mean[rows, aim]                                         # (R,)
    z = 1.0 + at * np.expm1(d)                                   # (..., R); 1 at δ = 0
    out = mean / z[..., None]
    out[..., rows, aim] = at * np.exp(d) / z
    return out


def _fit_delta(rows: np.ndarray, mean: np.ndarray, lam: np.ndarray, aim: np.ndarray) -> float:
    """The tilt of highest evidence plus Gaussian log prior (see the module) of ``rows``
    ``(R, S)`` under ``Dirichlet(lam (R,) × tilted mean (R, S))``: a grid on
    -DELTA_RANGE..DELTA_RANGE (0 among its points), then golden section; never below the
    best grid point (so never below δ = 0)."""
    def objective(delta: np.ndarray) -> np.ndarray:
        d = np.asarray(delta, dtype=np.float64)
        alpha = lam[:, None] * tilt_mean(mean, aim, d[..., None] + np.zeros(len(aim)))
        return row_evidences(rows, alpha).sum(axis=-1) - 0.5 * (d / DELTA_SCALE) ** 2

    grid = np.linspace(-DELTA_RANGE, DELTA_RANGE, _GRID)
    values = objective(grid)
    best = golden_max(lambda x: objective(np.array(x)), grid, values, tolerance=_TOLERANCE)
    i = int(np.argmax(values))
    return float(best) if objective(np.array(best)) >= values[i] else float(grid[i])


class TiltedPrior:
    """The shared prior of counts ``(K, S, A, S)`` with each kind's tilt per motion.

    ``aim`` ``(A,)`` (likeme.core.learning.aimed_prior.aims), ``motion`` ``(A,)``
    (:func:`action_motions`). Attributes after ``fit``: ``shared_`` the fitted
    SharedPrior, ``delta_`` ``(K, U)`` tilts [logits] (0 where the kind has no trial of
    the motion's tilted rows), ``tilted_`` ``(K, S, A)`` bool: the rows a tilt applies
    to, ``strength_`` and ``active_`` the shared prior's.
    """

    def __init__(self, *, aim: np.ndarray, motion: np.ndarray,
                 similarity: np.ndarray | None = None) -> None:
        self.aim, self.motion, self.similarity = np.asarray(aim), np.asarray(motion), similarity

    def fit(self, counts: np.ndarray) -> TiltedPrior:
        c = np.asarray(counts, dtype=np.float64)
        self.shared_ = shared = fit_shared(c, similarity=self.similarity)
        self.strength_, self.active_ = shared.strength_, shared.active_
        n_kinds, n_states, n_actions = c.shape[:3]
        aimed = (self.motion >= 0) & (self.aim >= 0)
        elsewhere = aimed[None, :] & (self.aim[None, :] != np.arange(n_states)[:, None])
        self.tilted_ = shared.active_ & elsewhere[None]                    # (K, S, A)
        n_motions = int(self.motion.max()) + 1 if aimed.any() else 0
        self.delta_ = np.zeros((n_kinds, n_motions))
        self._fit_deltas(c)
        return self

    def _fit_deltas(self, c: np.ndarray) -> None:
        """Each kind's tilt per motion, at the strengths ``strength_``."""
        n_states, n_actions = c.shape[1:3]
        aim_of = np.broadcast_to(self.aim[None, :], (n_states, n_actions))
        lam_of = np.broadcast_to(np.nan_to_num(self.strength_)[None, :], (n_states, n_actions))
        for k, u in np.ndindex(*self.delta_.shape):
            rows = self.tilted_[k] & (self.motion[None, :] == u) & (c[k].sum(axis=-1) > 0)
            if rows.any():
                self.delta_[k, u] = _fit_delta(c[k][rows], self.shared_.mean_[k][rows],
                                               lam_of[rows], aim_of[rows])

    def mean(self, delta: np.ndarray | None = None) -> np.ndarray:
        """``(K, S, A, S)``: the shared prior's means, tilted by ``delta`` ``(K, U)``
        (None: the fitted ``delta_``) on the tilted rows."""
        d = self.delta_ if delta is None else np.asarray(delta, dtype=np.float64)
        out = self.shared_.mean_.copy()
        k, s, a = np.nonzero(self.tilted_)
        out[k, s, a] = tilt_mean(out[k, s, a], self.aim[a], d[k, self.motion[a]])
        return out

    def pseudocounts(self, *, base: float | np.ndarray,
                     delta: np.ndarray | None = None) -> np.ndarray:
        """``(K, S, A, S)``: ``λ_a m'`` on active rows, ``base`` elsewhere (as
        SharedPrior.pseudocounts, which ``delta`` all 0 reproduces bit for bit)."""
        mean = self.mean(delta)
        out = np.array(np.broadcast_to(np.asarray(base, dtype=np.float64), mean.shape))
        lam = np.broadcast_to(self.strength_[None, None, :, None], mean.shape)
        where = np.broadcast_to(self.active_[..., None], mean.shape)
        out[where] = (lam * mean)[where]
        return out


def fit_tilted(counts: np.ndarray, *, aim: np.ndarray, motion: np.ndarray,
               similarity: np.ndarray | None = None) -> TiltedPrior:
    """:class:`TiltedPrior` fitted to ``counts`` ``(K, S, A, S)``."""
    return TiltedPrior(aim=aim, motion=motion, similarity=similarity).fit(counts)


def tilted_pseudocounts(counts: np.ndarray, *, aim: np.ndarray, motion: np.ndarray,
                        base: float | np.ndarray,
                        similarity: np.ndarray | None = None) -> np.ndarray:
    """``(K, S, A, S)`` pseudo-counts of the tilted shared prior fitted to ``counts``,
    ``base`` where the shared prior does not apply (see the module)."""
    return fit_tilted(counts, aim=aim, motion=motion, similarity=similarity).pseudocounts(
        base=base)
