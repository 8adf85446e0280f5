"""The new-kind study: how few trials a kind needs when the other kinds are known, with the
shared prior (likeme.core.shared_prior) against the kind learned alone.

Leave one kind out of the bank (likeme.experiments.exploration): the other kinds get
``others`` replayed trials per row (None: all of the bank's), the new kind ``n`` per row
for each ``n`` in ``per_row``. Both models see the same trials; the shared one decides
with ``--prior shared``, the alone one as the paper does (prior 0, the new kind's own
counts: under it the other kinds' counts change none of its decisions). Decision accuracy
is that of the new kind's decisions against the reference model of the whole bank (the
exploration study's metric), per held-out kind and seed.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from likeme.core.shared_prior import SHARED
from likeme.experiments.exploration import Bank, Judge, replay_order

__all__ = ["NEW_KIND_PER_ROW", "TransferResult", "transfer_counts", "transfer_study"]

#: Trials per row given to the new kind (the issue's: none, a few, the paper's 10).
NEW_KIND_PER_ROW = (0, 1, 2, 3, 5, 10)
#: The strategies compared: the decisions' prior of each.
STRATEGIES = {"shared": SHARED, "alone": 0.0}


@dataclass(frozen=True)
class TransferResult:
    """accuracy[strategy]: ``(n_kinds_left_out, n_seeds, len(per_row))`` decision accuracy
    of the new kind; kinds: the kinds left out in turn; strength: ``(kinds, seeds,
    per_row)`` the shared prior's fitted strength λ [pseudo-trials]."""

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


def transfer_study(bank: Bank, *, per_row: Sequence[int] = NEW_KIND_PER_ROW,
                   seeds: Sequence[int] = tuple(range(10)), others: int | None = 10,
                   tau: float = 0.5) -> TransferResult:
    """Leave each kind of the bank out in turn (see the module), over ``seeds``."""
    from likeme.core import Model

    d = bank.domain
    kinds = sorted({k for k, _, _ in bank.outcomes})
    judge = Judge(bank, tau)
    shape = (len(kinds), len(seeds), len(per_row))
    acc = {name: np.zeros(shape) for name in STRATEGIES}
    strength = np.full(shape, np.nan)
    for i, k in enumerate(kinds):
        for j, seed in enumerate(seeds):
            order = replay_order(bank, seed)
            for m, n in enumerate(per_row):
                counts = transfer_counts(bank, order, new=k, n=n, others=others)
                for name, prior in STRATEGIES.items():
                    acc[name][i, j, m] = judge.judge(counts, prior, d)[0][k].mean()
                fitted = Model.from_counts(counts, d, SHARED).transitions.shared_
                if fitted is not None and fitted.strength_ is not None:
                    strength[i, j, m] = fitted.strength_
    return TransferResult(per_row=tuple(per_row), kinds=tuple(d.kinds[k] for k in kinds),
                          seeds=tuple(seeds), others=others, accuracy=acc, strength=strength)
