"""Which trials to run next in a directed exploration: the rows with the highest value of
information for the decisions, by one of the objectives of ``OBJECTIVE_SCORES``.

- ``"success"`` (the default): the decisions' expected success (likeme.core.uncertainty.value);
- ``"correct"``: the probability that each decision is right up to a tie
  (likeme.core.uncertainty.correct): trials go where a decision is close, e.g. two actions within a
  few points of each other or a success near tau, and none where it is settled;
- ``"thompson"``: top-two Thompson sampling's exact shares (likeme.core.uncertainty.thompson): the
  actions that may still be the best of a decision that may still be wrong.

On the exploration study's bank (benchmarks/exploration.py, 50 seeds) the two are equally
accurate at every budget, and ``success`` scores the rows tens of times faster (a sum over
the Beta-binomial predictive against ``correct``'s 200-cell integrals), so it is the
default.

Rows never tried come first, in domain order (every row gets its first trial: the budget
floor). Then a batch takes the ``batch`` highest-scoring rows, one trial each (ties: fewer
trials, then domain order), so that a batch never piles onto one row on the strength of
one score; only when fewer rows than ``batch`` are worth at least ``WORTH_SHARE`` of the
best one does it go round those again (and when no row has any value, round the rows
with the fewest trials). Each round sees the outcomes
of the one before.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from likeme.base.errors import DataError
from likeme.core.uncertainty.correct import DEFAULT_TIE, correct_values
from likeme.core.uncertainty.thompson import thompson_values
from likeme.core.uncertainty.value import row_values

__all__ = ["Objective", "OBJECTIVE_SCORES", "OBJECTIVES", "DEFAULT_OBJECTIVE", "WORTH_SHARE",
           "check_objective", "row_scores", "choose_trials", "objectives_help"]

#: A row scorer: (counts, prior, targets, tau, weights, tie) -> ``(K, S, A)`` value per trial.
Scorer = Callable[[np.ndarray, float | np.ndarray, np.ndarray, float, np.ndarray, float],
                  np.ndarray]


@dataclass(frozen=True)
class Objective:
    """What a directed exploration's trials serve: ``score`` every row (arguments as
    likeme.core.uncertainty.value.row_values, plus the tie); ``help``: what it is, in a
    few words (``likeme explore --objective``'s help)."""

    score: Scorer
    help: str


def _success(counts: np.ndarray, prior: float | np.ndarray, targets: np.ndarray, tau: float,
             weights: np.ndarray, tie: float) -> np.ndarray:
    return row_values(counts, prior=prior, targets=targets, tau=tau, weights=weights)[0]


def _correct(counts: np.ndarray, prior: float | np.ndarray, targets: np.ndarray, tau: float,
             weights: np.ndarray, tie: float) -> np.ndarray:
    return correct_values(counts, prior=prior, targets=targets, tau=tau, weights=weights,
                          tie=tie)[0]


def _thompson(counts: np.ndarray, prior: float | np.ndarray, targets: np.ndarray, tau: float,
              weights: np.ndarray, tie: float) -> np.ndarray:
    return thompson_values(counts, prior=prior, targets=targets, tau=tau, weights=weights,
                           tie=tie)


#: name -> objective, the default first. A new objective: its values module and one entry.
OBJECTIVE_SCORES: dict[str, Objective] = {
    "success": Objective(_success, "the decisions' expected success"),
    "correct": Objective(_correct, f"the chance each decision is right, up to a tie of "
                                   f"{DEFAULT_TIE:g}"),
    "thompson": Objective(_thompson, "top-two Thompson sampling's exact shares"),
}
#: The objectives a directed exploration can serve, the default first.
OBJECTIVES = tuple(OBJECTIVE_SCORES)
DEFAULT_OBJECTIVE = OBJECTIVES[0]
#: A row worth less than this share of the best row's value per trial waits for a later
#: round rather than fill a batch (1%: it would take a hundred of its trials to match one).
WORTH_SHARE = 0.01


def check_objective(objective: object, *, flag: str = "--objective") -> str:
    """``objective`` if it is one of OBJECTIVES, else a DataError naming ``flag``."""
    if objective not in OBJECTIVES:
        raise DataError(f"{flag} must be one of {', '.join(OBJECTIVES)}, got {objective!r}")
    return str(objective)


def row_scores(counts: np.ndarray, *, prior: float | np.ndarray, targets: np.ndarray, tau: float,
               weights: np.ndarray, objective: str = DEFAULT_OBJECTIVE,
               tie: float = DEFAULT_TIE) -> np.ndarray:
    """``(K, S, A)`` value per trial of every row for ``objective`` (see the module)."""
    objective = check_objective(objective, flag="objective")
    return OBJECTIVE_SCORES[objective].score(counts, prior, targets, tau, weights, tie)


def objectives_help() -> str:
    """Every objective with its help, the default marked: ``'a' (default; ...) or 'b' (...)``."""
    return " or ".join(f"{name!r} ({'default; ' if name == DEFAULT_OBJECTIVE else ''}{o.help})"
                       for name, o in OBJECTIVE_SCORES.items())


def choose_trials(counts: np.ndarray, *, rows: np.ndarray, prior: float | np.ndarray,
                  targets: np.ndarray, tau: float, weights: np.ndarray, batch: int,
                  objective: str = DEFAULT_OBJECTIVE,
                  tie: float = DEFAULT_TIE) -> list[tuple[int, int, int]]:
    """The next ``batch`` trials as row indices ``(k, s, a)`` (see the module).

    counts: ``(K, S, A, S)`` trials so far; rows: ``(K, S, A)`` bool, the rows that may be
    tried; the rest as in likeme.core.uncertainty.value.row_values. Fewer than ``batch`` only when
    rows never tried are fewer (they are returned alone) or no row may be tried.
    """
    n = np.asarray(counts).sum(axis=-1)
    fresh = [_row(idx) for idx in np.argwhere(rows & (n == 0))]
    if fresh:
        return fresh[:batch]
    flat = np.flatnonzero(np.asarray(rows).reshape(-1))
    if not flat.size:
        return []
    score = row_scores(counts, prior=prior, targets=targets, tau=tau, weights=weights,
                       objective=objective, tie=tie)
    order = sorted(flat, key=lambda i: (-score.flat[i], int(n.flat[i]), int(i)))
    top = score.flat[order[0]]
    worth = [i for i in order if top > 0 and score.flat[i] >= WORTH_SHARE * top] or order
    picks = [worth[j % len(worth)] for j in range(batch)]  # round robin over the worthy
    return [_row(np.unravel_index(i, rows.shape)) for i in picks]


def _row(index: Sequence[Any] | np.ndarray) -> tuple[int, int, int]:
    """A row index ``(k, s, a)`` as Python ints."""
    k, s, a = index
    return int(k), int(s), int(a)
