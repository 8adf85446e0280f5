"""Calibration on held-out simulator trials: a model learned from part of a bank (see
likeme.experiments.exploration) predicts, and the bank's other trials of the same rows --
fresh seeds the model never saw -- are what executing those actions gives.

This checks the transition predictions that decisions rest on with many executions per
row (e.g. 90 held out of 100) at no simulation cost; it leaves out what the executed Table I
adds (perceiving the demonstration, the human's help), which ``likeme reproduce`` measures.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from likeme.core import Model, demonstrations
from likeme.experiments.calibration import binned
from likeme.experiments.calibration_noise import CELL_SDS
from likeme.experiments.exploration import Bank, directed_counts, replay_order, uniform_counts
from likeme.loops.explore.directed import DEFAULT_BATCH, DEFAULT_PRIOR, TrialChooser

__all__ = ["Holdout", "holdout", "ReplayedECE", "replayed_ece"]


@dataclass(frozen=True)
class Holdout:
    """Predictions of models learned from part of the bank checked on the bank's other
    (held-out, never seen) trials of the same rows: the reliability diagram over every
    distinct (kind, start, action, final) the decisions and the trajectory baseline use,
    and per seed and goal-based Table I cell (kind, motion) predicted, executed and its
    standard error."""

    reliability: Any
    cells: list[dict[str, Any]]

    @property
    def within_2se(self) -> float:
        return float(np.mean([abs(c["executed"] - c["predicted"]) <= CELL_SDS * c["se"]
                              for c in self.cells]))


def _holdout_seed(bank: Bank, order: dict, counts: np.ndarray, tau: float, rows: list,
                  cells: list, seed: int, prior: float | str,
                  executions: int | None = None) -> None:
    d = bank.domain
    model = Model.from_counts(counts, d, prior)
    probs, used = model.transitions.probs_, counts.sum(axis=-1)
    action = model.goals.decide_all(tau=tau).at_initial("action")
    seen: set = set()
    for k, kind in enumerate(d.kinds):
        if not any(key[0] == k for key in order):
            continue
        for motion in d.motions:
            cell = []
            for i_name, f_name in demonstrations(d):
                i, f = d.index("state", i_name), d.index("state", f_name)
                a = int(action[k, i, f])
                for b, goal in ((a, True), (d.index("action", d.mimic(motion=motion,
                                                                      final=f_name)), False)):
                    held = order[k, i, b][used[k, i, b]:] if b >= 0 else np.array([])
                    held = held[:executions]
                    freq = float(np.mean(held == f)) if len(held) else 0.0
                    if goal:
                        cell.append((probs[k, i, b, f] if b >= 0 else 0.0, freq, len(held)))
                    if b >= 0 and len(held) and (k, i, b, f) not in seen:
                        seen.add((k, i, b, f))
                        rows.append((probs[k, i, b, f], freq, len(held)))
            p, x, m = (np.array(v, float) for v in zip(*cell, strict=True))
            se = np.sqrt(np.sum(np.where(m > 0, x * (1 - x) / np.maximum(m, 1), 0))) / len(x)
            cells.append({"seed": seed, "kind": kind, "motion": motion,
                          "predicted": float(p.mean()), "executed": float(x.mean()),
                          "se": float(se)})


def holdout(bank: Bank, *, per_row: int = 10, seeds: Sequence[int] = tuple(range(10)),
            tau: float = 0.5, directed_prior: float | None = None, prior: float = 0.0,
            batch: int = DEFAULT_BATCH) -> Holdout:
    """Calibration of the model (pseudo-count ``prior``; 0 is the paper's) learned from
    ``per_row`` uniform trials per row (or, with ``directed_prior``, from a directed
    exploration of the same total budget), checked on each row's held-out bank trials,
    pooled over ``seeds``."""
    d = bank.domain
    rows: list = []
    cells: list = []
    kinds = [d.kinds[k] for k in sorted({k for k, _, _ in bank.outcomes})]
    states = [d.states[s] for s in sorted({s for _, s, _ in bank.outcomes})]
    planner = TrialChooser(d, kinds=kinds, states=states, actions=d.actions, focus=None,
                      prior=DEFAULT_PRIOR if directed_prior is None else directed_prior,
                      tau=tau, batch=batch)
    planner.rows &= bank.rows
    budget = np.array([per_row * int(planner.rows.sum())])
    for seed in seeds:
        order = replay_order(bank, seed)
        counts = (uniform_counts(bank, order, per_row) if directed_prior is None
                  else directed_counts(bank, order, budget, planner)[0])
        _holdout_seed(bank, order, counts, tau, rows, cells, seed, prior)
    p, x, m = (np.array(v, float) for v in zip(*rows, strict=True))
    return Holdout(reliability=binned(p, x, m), cells=cells)


@dataclass(frozen=True)
class ReplayedECE:
    """Per seed (n_seeds,): the ECE of the executed check replayed on the bank (see
    :func:`replayed_ece`) and its noise floor (a perfectly calibrated predictor's mean
    ECE with the same predictions and group sizes, likeme.experiments.calibration_noise)."""

    ece: np.ndarray
    floor: np.ndarray

    @property
    def share_within(self) -> float:
        """Share of seeds whose ECE is at most 0.05 (the issue's target)."""
        return float(np.mean(self.ece <= ECE_TARGET))


#: The calibration target's expected calibration error.
ECE_TARGET = 0.05


def replayed_ece(bank: Bank, *, per_row: int, seeds: Sequence[int], executions: int = 40,
                 prior: float | str = 0.0, tau: float = 0.5) -> ReplayedECE:
    """The executed check's ECE as a random quantity: for each seed, a model of
    ``per_row`` uniform trials per row (prior ``prior``: a number, ``"eb"`` fitted to them,
    or ``"aimed"``, likeme.core.learning.aimed_prior), its
    executed runs (goal-based decisions and trajectory actions, each distinct group once)
    "executed" ``executions`` times by the row's next held-out bank trials (real
    simulator outcomes the model never saw); the reliability diagram of that seed."""
    from likeme.core.learning.empirical_bayes import resolve_prior
    from likeme.experiments.calibration_noise import noise_floor

    eces, floors = [], []
    for seed in seeds:
        order = replay_order(bank, seed)
        counts = uniform_counts(bank, order, per_row)
        rows: list = []
        _holdout_seed(bank, order, counts, tau, rows, [], seed,
                      resolve_prior(prior, counts), executions)
        p, x, m = (np.array(v, float) for v in zip(*rows, strict=True))
        eces.append(binned(p, x, m).ece)
        floors.append(noise_floor(p, m.astype(np.int64), seed=seed, draws=200).mean)
    return ReplayedECE(np.array(eces), np.array(floors))
