"""The whole table: decision accuracy over every decision of the domain against trials in
all, for the paper's uniform exploration (prior 0), today's directed exploration (aimed
belief, decisions with prior 0) and directed exploration with the shared belief across
kinds (decisions with the shared prior), on the bank replayed seed by seed
(likeme.experiments.exploration). The question: how many trials reach the accuracy
uniform reaches with the paper's 10 per row?
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from likeme.core.learning.aimed_prior import AIMED
from likeme.core.learning.shared_prior import SHARED
from likeme.experiments.exploration import (
    Bank,
    Judge,
    directed_counts,
    replay_order,
    uniform_counts,
)
from likeme.loops.explore.directed import DEFAULT_BATCH, TrialChooser

__all__ = ["UNIFORM", "TABLE_DIRECTED_PER_ROW", "Curves", "whole_table"]

UNIFORM = "uniform, prior 0 (paper)"
#: (label, belief of the directed choices, prior of the decisions)
DIRECTED: tuple[tuple[str, str, float | str], ...] = (
    ("directed, aimed belief, prior 0 (the default)", AIMED, 0.0),
    ("directed, shared belief, prior shared", SHARED, SHARED))
#: Uniform budgets compared, in trials per row (10: the paper's).
TABLE_UNIFORM_PER_ROW = (1, 2, 3, 4, 5, 6, 8, 10)
#: Directed budgets, in trials per row of the same total: up to 6 (the question is how
#: far below 10 they reach uniform's 10).
TABLE_DIRECTED_PER_ROW = (1, 2, 3, 4, 5, 6)


@dataclass(frozen=True)
class Curves:
    """budgets[label]: (B,) trials in all; accuracy[label]: (n_seeds, B)."""

    seeds: tuple[int, ...]
    budgets: dict[str, np.ndarray]
    accuracy: dict[str, np.ndarray]

    def mean(self, label: str) -> np.ndarray:
        return self.accuracy[label].mean(axis=0)

    def sem(self, label: str) -> np.ndarray:
        x = self.accuracy[label]
        return x.std(axis=0, ddof=1) / np.sqrt(len(x)) if len(x) > 1 else np.zeros(x.shape[1])

    def paired(self, a: tuple[str, int], b: tuple[str, int]) -> tuple[float, float]:
        """Mean and s.e. over seeds of accuracy ``a`` minus ``b``, each (label, budget)."""
        x = (self.accuracy[a[0]][:, list(self.budgets[a[0]]).index(a[1])]
             - self.accuracy[b[0]][:, list(self.budgets[b[0]]).index(b[1])])
        return float(x.mean()), float(x.std(ddof=1) / np.sqrt(len(x))) if len(x) > 1 else 0.0


def whole_table(bank: Bank, *, seeds: Sequence[int], tau: float = 0.5,
                uniform: Sequence[int] = TABLE_UNIFORM_PER_ROW,
                directed: Sequence[int] = TABLE_DIRECTED_PER_ROW,
                extra: Sequence[tuple[str, str, float | str, int]] = (),
                also: Sequence[int] = ()) -> Curves:
    """The curves of the module over ``seeds`` (budgets in trials per row). ``extra``:
    more directed curves, each (label, belief, decisions' prior, batch); ``also``: more
    directed budgets, in trials in all."""
    d = bank.domain
    kinds = [d.kinds[k] for k in sorted({k for k, _, _ in bank.outcomes})]
    states = [d.states[s] for s in sorted({s for _, s, _ in bank.outcomes})]
    planners = []
    curves = [(*entry, DEFAULT_BATCH) for entry in DIRECTED] + list(extra)
    for _, belief, _, batch in curves:
        planner = TrialChooser(d, kinds=kinds, states=states, actions=d.actions, focus=None,
                          prior=belief, tau=tau, batch=batch)
        planner.rows &= bank.rows
        planners.append(planner)
    n_rows = int(planners[0].rows.sum())
    budgets = {UNIFORM: np.array([n * n_rows for n in uniform])}
    directed_trials = sorted({n * n_rows for n in directed} | {int(b) for b in also})
    budgets.update({label: np.array(directed_trials) for label, _, _, _ in curves})
    acc = {label: np.zeros((len(seeds), len(b))) for label, b in budgets.items()}
    judge = Judge(bank, tau)
    for i, seed in enumerate(seeds):
        order = replay_order(bank, seed)
        for j, n in enumerate(uniform):
            acc[UNIFORM][i, j] = judge.score(uniform_counts(bank, order, n), 0.0, d)[0]
        for (label, _, prior, _), planner in zip(curves, planners, strict=True):
            snaps = directed_counts(bank, order, budgets[label], planner)
            for j, counts in enumerate(snaps):
                acc[label][i, j] = judge.score(counts, prior, d)[0]
    return Curves(seeds=tuple(seeds), budgets=budgets, accuracy=acc)
