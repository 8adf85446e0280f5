"""The teacher study: a seeded stream of demonstrations from a teacher with a few favourite
decisions, and exploration that follows it (likeme.core.uncertainty.teacher) against
exploration that serves every decision alike and the paper's uniform trials.

A teacher (one per seed) favours ``FAVOURITES`` of the decision cells (kind, start, goal
elsewhere): each demonstration asks for one of them with chance ``FAVOURITE_SHARE``
(evenly), else for any other cell (evenly). After each demonstration the robot spends
``per_demo`` trials chosen by the directed planner (likeme.loops.explore.directed) with each
decision weighted by the teacher's belief so far (*teacher-directed*), or alike
(*directed*); *uniform* spends the same totals ``n`` per row. All three replay the bank's
trials in the seed's order (likeme.experiments.exploration). The score at a budget is the
expected decision accuracy on the teacher's next demonstration: the teacher's chance of
each cell times whether the model's decision for it agrees with the reference's.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from likeme.core.uncertainty.objectives import choose_trials
from likeme.core.uncertainty.teacher import allowed_cells, teacher_weights
from likeme.experiments.exploration import (
    Bank,
    Judge,
    draw_replayed,
    replay_order,
    uniform_counts,
)
from likeme.loops.explore.directed import DEFAULT_BATCH, DEFAULT_BELIEF, TrialChooser

__all__ = ["FAVOURITES", "FAVOURITE_SHARE", "TEACHER_PER_ROW", "TeacherResult", "teacher",
           "teacher_study"]

#: How many decision cells a teacher favours (a few of the paper's 12).
FAVOURITES = 3
#: The chance a demonstration asks for one of the favourites.
FAVOURITE_SHARE = 0.9
#: Budgets compared, as trials per row of the uniform exploration of the same total.
TEACHER_PER_ROW = (1, 2, 3, 4, 5, 6, 8, 10)
STRATEGIES = ("teacher-directed", "directed", "uniform")


def teacher(allowed: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """``(K, S, G)``: a teacher's chance of asking for each cell (see the module)."""
    cells = np.flatnonzero(allowed)
    favourite = rng.choice(cells, size=min(FAVOURITES, len(cells)), replace=False)
    p = np.zeros(allowed.size)
    rest = np.setdiff1d(cells, favourite)
    p[favourite] = FAVOURITE_SHARE / len(favourite) if len(rest) else 1.0 / len(favourite)
    if len(rest):
        p[rest] = (1.0 - FAVOURITE_SHARE) / len(rest)
    return p.reshape(allowed.shape)


@dataclass(frozen=True)
class TeacherResult:
    """accuracy[strategy]: ``(n_seeds, B)`` expected accuracy on the teacher's next
    demonstration at each of ``budgets`` (B,) trials in all."""

    budgets: np.ndarray
    seeds: tuple[int, ...]
    per_demo: int
    accuracy: dict[str, np.ndarray]

    def mean(self, strategy: str) -> np.ndarray:
        return self.accuracy[strategy].mean(axis=0)

    def sem(self, strategy: str) -> np.ndarray:
        x = self.accuracy[strategy]
        return x.std(axis=0, ddof=1) / np.sqrt(len(x)) if len(x) > 1 else np.zeros(x.shape[1])

    def paired(self, a: str, b: str, j: int) -> tuple[float, float]:
        x = self.accuracy[a][:, j] - self.accuracy[b][:, j]
        se = x.std(ddof=1) / np.sqrt(len(x)) if len(x) > 1 else 0.0
        return float(x.mean()), float(se)


def _replay(bank: Bank, order: dict, planner: TrialChooser, budgets: np.ndarray, *,
            truth: np.ndarray | None, per_demo: int, rng: np.random.Generator) -> list:
    """Counts after each budget of a replayed directed exploration; with ``truth`` the
    teacher demonstrates before every ``per_demo`` trials and the weights follow."""
    counts = np.zeros_like(bank.counts)
    used = np.zeros(bank.rows.shape, dtype=np.int64)
    seen = np.zeros(truth.shape if truth is not None else (0,), dtype=np.int64)
    allowed = planner.weights > 0
    snapshots, total = [], 0
    for budget in budgets:
        while total < budget:
            weights = planner.weights
            if truth is not None:
                if total % per_demo == 0:  # the next demonstration comes in
                    cell = rng.choice(truth.size, p=truth.reshape(-1))
                    seen.flat[cell] += 1
                weights = planner.weights * teacher_weights(seen, allowed)
            rows = planner.rows & (used < bank.per_row)
            if not rows.any():
                break
            size = int(min(planner.batch, budget - total, per_demo - total % per_demo))
            picks = choose_trials(counts, rows=rows, prior=planner.belief(counts),
                                  targets=planner.targets, tau=planner.tau,
                                  weights=weights, objective=planner.objective, batch=size)
            total += draw_replayed(picks, counts=counts, used=used, order=order,
                                   per_row=bank.per_row)
        snapshots.append(counts.copy())
    return snapshots


def _cell_chance(truth: np.ndarray, judge: Judge, targets: Sequence[int]) -> np.ndarray:
    """``(K, n_demos)``: the teacher's chance of each of the judge's decisions (the first
    goal aiming at the demonstration's final state; 0 when none does)."""
    goal = np.array([list(targets).index(f) if f in targets else -1 for f in judge.ff])
    p = np.where(goal >= 0, truth[:, judge.ii, np.maximum(goal, 0)], 0.0)
    return p / p.sum()


def teacher_study(bank: Bank, *, per_row: Sequence[int] = TEACHER_PER_ROW,
                  seeds: Sequence[int] = tuple(range(10)), per_demo: int = 12,
                  tau: float = 0.5, belief: float | str = DEFAULT_BELIEF,
                  decision_prior: float | str = 0.0) -> TeacherResult:
    """Teacher-directed vs directed vs uniform on ``seeds`` (see the module); decisions
    with ``decision_prior`` (0: the paper's estimates)."""
    d = bank.domain
    kinds = [d.kinds[k] for k in sorted({k for k, _, _ in bank.outcomes})]
    states = [d.states[s] for s in sorted({s for _, s, _ in bank.outcomes})]
    planner = TrialChooser(d, kinds=kinds, states=states, actions=d.actions, focus=None,
                      prior=belief, tau=tau, batch=DEFAULT_BATCH)
    planner.rows &= bank.rows
    n_rows = int(planner.rows.sum())
    budgets = np.array([n * n_rows for n in per_row])
    judge = Judge(bank, tau)
    allowed = allowed_cells(d) & (planner.weights > 0)
    acc = {name: np.zeros((len(seeds), len(budgets))) for name in STRATEGIES}
    for i, seed in enumerate(seeds):
        rng = np.random.default_rng([seed, 27])  # the teacher's own stream
        truth = teacher(allowed, rng)
        order = replay_order(bank, seed)
        runs = {"teacher-directed": _replay(bank, order, planner, budgets, truth=truth,
                                            per_demo=per_demo, rng=rng),
                "directed": _replay(bank, order, planner, budgets, truth=None,
                                    per_demo=per_demo, rng=rng),
                "uniform": [uniform_counts(bank, order, n) for n in per_row]}
        p = _cell_chance(truth, judge, d.targets())  # (K, n_demos)
        for name, snaps in runs.items():
            for j, counts in enumerate(snaps):
                good = judge.judge(counts, decision_prior, d)[0]
                acc[name][i, j] = float((p * good).sum())
    return TeacherResult(budgets=budgets, seeds=tuple(seeds), per_demo=per_demo,
                         accuracy=acc)
