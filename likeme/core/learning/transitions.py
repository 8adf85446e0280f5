"""TransitionModel: ``P(X_f | X_i, A)`` per object kind from trial counts (Fig. 2a,
Algorithm 1 lines 1-6)."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from likeme.base.errors import DataError
from likeme.base.limits import MAX_COST, MAX_PRIOR
from likeme.core.domain import Domain
from likeme.core.learning.aimed_prior import AIMED, aimed_pseudocounts, aims
from likeme.core.learning.experience import MAX_COUNT, Experience, count_experiences
from likeme.core.learning.shared_prior import SHARED, fit_shared
from likeme.core.learning.tilted_prior import SHARED_TILT, action_motions, fit_tilted

__all__ = ["TransitionModel", "check_prior", "check_model_prior", "check_nonnegative",
           "check_counts", "total_count"]


def check_nonnegative(value: object, *, name: str, maximum: float = MAX_COST) -> float:
    """``value`` as a finite float in 0..``maximum``, or DataError naming ``name`` (a flag or
    a key) and the range: the one check of pseudo-counts and costs (both bounded so that
    no sum or product of them overflows; see likeme.base.limits). A bool is not a number
    here."""
    if isinstance(value, bool):
        raise DataError(f"{name} must be a number >= 0, got {value!r}")
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError, OverflowError):
        raise DataError(f"{name} must be a number >= 0, got {value!r}") from None
    if not np.isfinite(x) or x < 0:
        raise DataError(f"{name} must be a finite number >= 0, got {value!r}")
    if x > maximum:
        raise DataError(f"{name} must be a number in 0..{maximum:.0f}, got {value!r}")
    return x


def check_prior(prior: object, *, flag: str = "prior") -> float:
    """The Dirichlet pseudo-count as a float in 0..MAX_PRIOR, or DataError naming ``flag``."""
    return check_nonnegative(prior, name=flag, maximum=MAX_PRIOR)


def check_model_prior(prior: object, *, flag: str = "prior") -> float | str:
    """A model's prior: a pseudo-count >= 0 (check_prior), AIMED
    (likeme.core.learning.aimed_prior), SHARED (likeme.core.learning.shared_prior) or
    SHARED_TILT (likeme.core.learning.tilted_prior), or DataError naming ``flag`` and the
    choices."""
    if prior in (AIMED, SHARED, SHARED_TILT):
        return str(prior)
    try:
        return check_prior(prior, flag=flag)
    except DataError:
        raise DataError(f"{flag} must be a number in 0..{MAX_PRIOR:.0f}, {AIMED}, {SHARED} or "
                        f"{SHARED_TILT}, got {prior!r}") from None


def check_counts(counts: object, domain: Domain, *, where: str = "counts") -> np.ndarray:
    """``counts`` as an int64 array of the domain's shape, non-negative integers, or DataError."""
    arr = np.asarray(counts)
    if arr.shape != domain.shape:
        raise DataError(f"{where}: shape {arr.shape} does not match the domain's "
                        f"(n_kinds, n_states, n_actions, n_states) = {domain.shape}")
    if arr.dtype == object or not (np.issubdtype(arr.dtype, np.integer)
                                   or np.issubdtype(arr.dtype, np.floating)):
        raise DataError(f"{where}: counts must be numbers, got dtype {arr.dtype}")
    if arr.size and (not np.all(np.isfinite(arr)) or np.any(arr < 0)
                     or np.any(arr != np.floor(arr))):
        raise DataError(f"{where}: counts must be non-negative integers")
    if arr.size and np.max(arr) > MAX_COUNT:
        raise DataError(f"{where}: a count of {np.max(arr)!r} is more than the maximum "
                        f"{MAX_COUNT} (2**53)")
    out = arr.astype(np.int64)
    if total_count(out) > MAX_COUNT:
        raise DataError(f"{where}: counts add up to {total_count(out)}, more than the maximum "
                        f"{MAX_COUNT} (2**53)")
    return out


def total_count(counts: np.ndarray) -> int:
    """The exact sum of an int64 array of counts each <= MAX_COUNT (no int64 overflow:
    summed as Python integers when int64 could overflow)."""
    if counts.size == 0:
        return 0
    if int(np.max(counts)) * counts.size < 2**63:
        return int(counts.sum())
    return sum(int(x) for x in counts.flat)


class TransitionModel:
    """Counts per (kind, state, action, next state) and the transition probabilities.

    ``prior=0`` is maximum likelihood (the paper); ``prior>0`` adds a symmetric Dirichlet
    pseudo-count to every next state (posterior mean). With ``prior=0`` an *unexplored*
    (state, action) -- no trials -- has an all-zero row, never a silent uniform one.
    ``prior="aimed"`` gives every row whose action aims at another state its own
    pseudo-counts, fitted to the counts by empirical Bayes (likeme.core.learning.aimed_prior,
    base 0: the other rows keep the paper's estimates). ``prior="shared"`` gives every row
    the Dirichlet the other kinds' counts of its (state, action) support
    (likeme.core.learning.shared_prior, base 0); such a row counts as explored (it has the
    other kinds' evidence) even before its own first trial. ``prior="shared-tilt"`` is the
    shared prior with each kind's tilt per motion (likeme.core.learning.tilted_prior).

    Attributes after ``fit``:
        counts_   (n_kinds, n_states, n_actions, n_states) int64
        explored_ (n_kinds, n_states, n_actions) bool, any trial (for "shared": or any
                  trial of another kind from the same state with the same action)
        probs_    (n_kinds, n_states, n_actions, n_states) float64, rows sum to 1 or are 0
        pseudo_counts_ (n_kinds, n_states, n_actions, n_states) float64 for "aimed",
                  "shared" and "shared-tilt", else None (the scalar ``prior`` for every cell)
        shared_   the fitted SharedPrior for "shared" and "shared-tilt", else None
        tilt_     the fitted TiltedPrior for "shared-tilt", else None

    ``similarity``: ``(n_kinds, n_kinds)`` weights of the shared prior (how alike the
    kinds are; likeme.core.learning.shared_prior), None: all alike. Only "shared" and
    "shared-tilt" read it.
    """

    def __init__(self, *, domain: Domain | None = None, prior: float | str = 0.0,
                 similarity: np.ndarray | None = None) -> None:
        self.domain = domain
        self.prior = prior
        self.similarity = similarity

    def fit(self, experiences: Iterable[Experience]) -> TransitionModel:
        """Learn from trials ``(kind, state, action, next_state)``."""
        domain = self.domain or Domain.default()
        return self.fit_counts(count_experiences(experiences, domain))

    def fit_counts(self, counts: np.ndarray) -> TransitionModel:
        """Learn from a counts array ``(n_kinds, n_states, n_actions, n_states)``."""
        domain = self.domain or Domain.default()
        prior = check_model_prior(self.prior)
        c = check_counts(counts, domain)
        self.domain_ = domain
        self.counts_ = c
        self.counts_.setflags(write=False)
        totals = c.sum(axis=-1, keepdims=True)
        self.explored_ = totals[..., 0] > 0
        self.pseudo_counts_ = None
        self.shared_ = None
        self.tilt_ = None
        if prior in (AIMED, SHARED, SHARED_TILT):  # each row's own pseudo-counts
            if prior == AIMED:
                pseudo = aimed_pseudocounts(c, aims(domain), base=0.0)
            elif prior == SHARED_TILT:
                self.tilt_ = fit_tilted(c, aim=aims(domain), motion=action_motions(domain),
                                        similarity=self.similarity)
                self.shared_ = self.tilt_.shared_
                pseudo = self.tilt_.pseudocounts(base=0.0)
                self.explored_ = self.explored_ | self.shared_.active_
            else:
                self.shared_ = fit_shared(c, similarity=self.similarity)
                pseudo = self.shared_.pseudocounts(base=0.0)
                self.explored_ = self.explored_ | self.shared_.active_
            pseudo.setflags(write=False)
            self.pseudo_counts_ = pseudo
            denom = totals + pseudo.sum(axis=-1, keepdims=True)
            numerator = c + pseudo
        else:
            denom = totals + prior * c.shape[-1]
            numerator = c + prior
        with np.errstate(invalid="ignore", divide="ignore"):
            probs = np.where(denom > 0, numerator / np.where(denom > 0, denom, 1), 0.0)
        self.probs_ = probs
        self.probs_.setflags(write=False)
        return self

    def _check_fitted(self) -> None:
        if not hasattr(self, "probs_"):
            raise DataError("TransitionModel is not fitted; call fit() or fit_counts() first")

    def proba(self, kind: str, state: str, action: str) -> dict[str, float]:
        """``P(X_f | state, action)`` for ``kind`` as next state -> probability
        (all 0 for an unexplored pair when ``prior=0``)."""
        self._check_fitted()
        d = self.domain_
        row = self.probs_[d.index("kind", kind), d.index("state", state), d.index("action", action)]
        return {s: float(p) for s, p in zip(d.states, row, strict=True)}

    def __repr__(self) -> str:
        n = int(self.counts_.sum()) if hasattr(self, "counts_") else None
        return f"TransitionModel(prior={self.prior!r}, trials={n})"
