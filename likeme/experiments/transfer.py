"""The new-kind study: how few trials a kind needs when the other kinds are known, with the
shared prior (likeme.core.learning.shared_prior) against the kind learned alone.

Leave one kind out of the bank (likeme.experiments.exploration): the other kinds get
``others`` replayed trials per row (None: all of the bank's), the new kind ``n`` per row
for each ``n`` in ``per_row``. Both models see the same trials; the shared one decides
with ``--prior shared``, the alone one as the paper does (prior 0, the new kind's own
counts: under it the other kinds' counts change none of its decisions). *Shared,
directed* spends the same ``n`` trials per row of the new kind in all where a directed
exploration with the shared belief chooses (``likeme explore --kinds NEW --budget N
--prior shared``: the rows where the shared prior is least sure for the decisions) and
decides with the shared prior. Decision accuracy
is that of the new kind's decisions against the reference model of the whole bank (the
exploration study's metric), per held-out kind and seed.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from likeme.core.learning.shared_prior import SHARED
from likeme.core.learning.tilted_prior import SHARED_TILT
from likeme.core.uncertainty.objectives import choose_trials
from likeme.experiments.exploration import Bank, Judge, replay_order
from likeme.loops.explore.directed import DEFAULT_BATCH, TrialChooser

__all__ = ["NEW_KIND_PER_ROW", "TransferResult", "transfer_counts", "transfer_study"]

#: Trials per row given to the new kind (the issue's: none, a few, the paper's 10).
NEW_KIND_PER_ROW = (0, 1, 2, 3, 5, 10)
#: The strategies compared: the decisions' prior of each.
STRATEGIES: dict[str, float | str] = {"shared": SHARED, "alone": 0.0}
DIRECTED = "shared, directed"
#: With ``similarity``: the shared prior weighted by how alike the kinds are
#: (likeme.spec.similarity), uniform and directed trials.
ALIKE, ALIKE_DIRECTED = "shared-alike", "shared-alike, directed"
#: With ``tilt``: the shared prior with each kind's tilt per motion
#: (likeme.core.learning.tilted_prior), uniform trials and trials directed by its belief.
TILT, TILT_DIRECTED = SHARED_TILT, "shared-tilt, directed"


@dataclass(frozen=True)
class TransferResult:
    """accuracy[strategy]: ``(n_kinds_left_out, n_seeds, len(per_row))`` decision accuracy
    of the new kind; kinds: the kinds left out in turn; strength: ``(kinds, seeds,
    per_row)`` the shared prior's fitted strength λ, mean over the actions [pseudo-trials]."""

    per_row: tuple[int, ...]
    kinds: tuple[str, ...]
    seeds: tuple[int, ...]
    others: int | None
    accuracy: dict[str, np.ndarray]
    strength: np.ndarray

    def per_seed(self, strategy: str) -> np.ndarray:
        """``(n_seeds, len(per_row))``: accuracy averaged over the kinds left out."""
        return self.accuracy[strategy].mean(axis=0)

    def mean(self, strategy: str) -> np.ndarray:
        return self.per_seed(strategy).mean(axis=0)

    def sem(self, strategy: str) -> np.ndarray:
        x = self.per_seed(strategy)
        return x.std(axis=0, ddof=1) / np.sqrt(len(x)) if len(x) > 1 else np.zeros(x.shape[1])

    def paired(self, a: tuple[str, int], b: tuple[str, int]) -> tuple[float, float]:
        """Mean and standard error over seeds of accuracy ``a`` minus ``b``, each a
        (strategy, trials per row)."""
        x = (self.per_seed(a[0])[:, self.per_row.index(a[1])]
             - self.per_seed(b[0])[:, self.per_row.index(b[1])])
        se = x.std(ddof=1) / np.sqrt(len(x)) if len(x) > 1 else 0.0
        return float(x.mean()), float(se)


def transfer_counts(bank: Bank, order: dict, *, new: int, n: int,
                    others: int | None) -> np.ndarray:
    """``(K, S, A, S)``: the first ``others`` replayed trials of every row of the other kinds
    (None: all) and the first ``n`` of kind ``new``'s rows."""
    counts = np.zeros_like(bank.counts)
    for (k, s, a), out in order.items():
        take = n if k == new else (len(out) if others is None else others)
        counts[k, s, a] = np.bincount(out[:take], minlength=counts.shape[-1])
    return counts


def directed_new_kind(bank: Bank, order: dict, planner: TrialChooser, *, start: np.ndarray,
                      budget: int) -> np.ndarray:
    """``start`` (the other kinds' counts) plus ``budget`` trials of the planner's rows,
    chosen round by round with its belief, drawn from the bank in ``order``."""
    counts = start.copy()
    used = np.zeros(bank.rows.shape, dtype=np.int64)
    total = 0
    while total < budget:
        rows = planner.rows & (used < bank.per_row)
        if not rows.any():
            break
        for k, s, a in choose_trials(counts, rows=rows, prior=planner.belief(counts),
                                     targets=planner.targets, tau=planner.tau,
                                     weights=planner.weights, objective=planner.objective,
                                     batch=int(min(planner.batch, budget - total))):
            if used[k, s, a] < bank.per_row:
                counts[k, s, a, order[k, s, a][used[k, s, a]]] += 1
                used[k, s, a] += 1
                total += 1
    return counts


def _planner(bank: Bank, kind: int, tau: float, similarity: np.ndarray | None = None,
             belief: str = SHARED) -> TrialChooser:
    d = bank.domain
    states = [d.states[s] for s in sorted({s for _, s, _ in bank.outcomes})]
    planner = TrialChooser(d, kinds=[d.kinds[kind]], states=states, actions=d.actions,
                      focus=None, prior=belief, tau=tau, batch=DEFAULT_BATCH,
                      similarity=similarity)
    planner.rows &= bank.rows
    return planner


def transfer_study(bank: Bank, *, per_row: Sequence[int] = NEW_KIND_PER_ROW,
                   seeds: Sequence[int] = tuple(range(10)), others: int | None = 10,
                   tau: float = 0.5, similarity: np.ndarray | None = None,
                   tilt: bool = False) -> TransferResult:
    """Leave each kind of the bank out in turn (see the module), over ``seeds``;
    ``similarity`` ``(K, K)``: also the shared prior with these kind weights (ALIKE,
    ALIKE_DIRECTED); ``tilt``: also the tilted shared prior (TILT, TILT_DIRECTED)."""
    from likeme.core import Model

    d = bank.domain
    kinds = sorted({k for k, _, _ in bank.outcomes})
    judge = Judge(bank, tau)
    shape = (len(kinds), len(seeds), len(per_row))
    names = ((*STRATEGIES, DIRECTED) + (() if similarity is None else (ALIKE, ALIKE_DIRECTED))
             + ((TILT, TILT_DIRECTED) if tilt else ()))
    acc = {name: np.zeros(shape) for name in names}
    strength = np.full(shape, np.nan)
    for i, k in enumerate(kinds):
        planner = _planner(bank, k, tau)
        alike = None if similarity is None else _planner(bank, k, tau, similarity)
        tilted = _planner(bank, k, tau, belief=SHARED_TILT) if tilt else None
        for j, seed in enumerate(seeds):
            order = replay_order(bank, seed)
            start = transfer_counts(bank, order, new=k, n=0, others=others)
            for m, n in enumerate(per_row):
                counts = transfer_counts(bank, order, new=k, n=n, others=others)
                for name, prior in STRATEGIES.items():
                    acc[name][i, j, m] = judge.judge(counts, prior, d)[0][k].mean()
                chosen = directed_new_kind(bank, order, planner, start=start,
                                           budget=n * int(planner.rows.sum()))
                acc[DIRECTED][i, j, m] = judge.judge(chosen, SHARED, d)[0][k].mean()
                if alike is not None:
                    acc[ALIKE][i, j, m] = judge.judge(counts, SHARED, d,
                                                      similarity=similarity)[0][k].mean()
                    chosen = directed_new_kind(bank, order, alike, start=start,
                                               budget=n * int(alike.rows.sum()))
                    acc[ALIKE_DIRECTED][i, j, m] = judge.judge(
                        chosen, SHARED, d, similarity=similarity)[0][k].mean()
                if tilted is not None:
                    acc[TILT][i, j, m] = judge.judge(counts, SHARED_TILT, d)[0][k].mean()
                    chosen = directed_new_kind(bank, order, tilted, start=start,
                                               budget=n * int(tilted.rows.sum()))
                    acc[TILT_DIRECTED][i, j, m] = judge.judge(chosen, SHARED_TILT,
                                                              d)[0][k].mean()
                fitted = Model.from_counts(counts, d, SHARED).transitions.shared_
                if fitted is not None and not np.isnan(fitted.strength_).all():
                    strength[i, j, m] = np.nanmean(fitted.strength_)
    return TransferResult(per_row=tuple(per_row), kinds=tuple(d.kinds[k] for k in kinds),
                          seeds=tuple(seeds), others=others, accuracy=acc, strength=strength)
