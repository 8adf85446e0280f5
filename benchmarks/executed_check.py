"""The executed Table I check of the calibration target: at the paper's budget (360 trials),
is every goal-based cell's executed success within two standard errors of its prediction,
and what is the reliability diagram's ECE over all executed runs?

Models, all from the exploration bank of benchmarks/exploration.py (seed 1000):
- uniform: the bank's trials 0..9 of every row (exactly ``likeme explore --trials 10
  --seed 1000``, whose trial seeds they are);
- directed: the bank replayed in trial order by the directed planner (exactly ``likeme
  explore --budget 360 --seed 1000``, with the same ``--belief``: the same choices
  see the same outcomes);
each decided with prior 0 (the paper) and ``--prior eb`` (likeme.core.learning.empirical_bayes).
Executions: 40 per demonstration on the simulator, cached in ``--runs`` and shared by all
models (runs depend on the deed and its scene seed only); the first call runs about 1300.

    nice -n 10 .venv/bin/python benchmarks/executed_check.py --workers 2

Each ECE is printed next to its noise floor (the ECE a perfectly calibrated predictor gets
with these predictions and groups of 40; likeme.experiments.calibration_noise), and the
debiased calibration error. ``--replay-seeds N`` (default 100) then replays the check on
the bank (likeme.experiments.holdout.replayed_ece): the ECE's distribution over N models
of 10, 20, 30 and 60 uniform trials per row, each "executed" by 40 held-out bank trials.

A cell's standard error: sqrt(sum_d p_d (1 - p_d) / 40) / n_demos over its demonstrations'
executed rates p_d.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from likeme.core import Domain, Model, evaluate
from likeme.core.learning.aimed_prior import AIMED
from likeme.core.learning.empirical_bayes import fit_prior
from likeme.core.uncertainty.objectives import DEFAULT_OBJECTIVE
from likeme.experiments.cache import RunCache
from likeme.experiments.calibration import reliability, reliability_groups
from likeme.experiments.calibration_noise import debiased_error, noise_floor
from likeme.experiments.executed import executed_table
from likeme.experiments.exploration import Bank, bank_from_records, directed_counts
from likeme.experiments.holdout import replayed_ece
from likeme.experiments.settings import ReproduceSettings
from likeme.loops.explore import ExecutorSettings, simulated_robot
from likeme.loops.explore.directed import DEFAULT_BATCH, DEFAULT_BELIEF, TrialChooser

HERE = Path(__file__).resolve().parent
BUDGET = 360  # the paper's: 10 trials per (kind, state, action)
EXECUTIONS = 40  # per demonstration (the target's minimum)
REPLAY_PER_ROW = (10, 20, 30, 60)  # uniform trials per row of the replayed check


def _uniform(bank: Bank, per_row: int) -> np.ndarray:
    counts = np.zeros_like(bank.counts)
    for (k, s, a), out in bank.outcomes.items():
        counts[k, s, a] = np.bincount(out[:per_row], minlength=counts.shape[-1])
    return counts


def _directed(bank: Bank, objective: str, belief: float | str) -> np.ndarray:
    d = bank.domain
    planner = TrialChooser(d, kinds=d.kinds, states=d.start_states, actions=d.actions, focus=None,
                      prior=belief, tau=0.5, batch=DEFAULT_BATCH, objective=objective)
    return directed_counts(bank, bank.outcomes, np.array([BUDGET]), planner)[0]


def check(model: Model, cache: RunCache, workers: int, label: str) -> dict:
    table = executed_table(model, simulated_robot,
                           settings=ReproduceSettings(executions=EXECUTIONS), cache=cache,
                           executor=ExecutorSettings(workers=workers))
    rel = reliability(model, table, executions=EXECUTIONS)
    pred, freq = reliability_groups(model, table)
    runs = np.full(len(pred), EXECUTIONS)
    floor = noise_floor(pred, runs, measured=rel.ece)
    debiased = debiased_error(pred, freq, runs)
    predicted = evaluate(model, tau=0.5)
    cells = []
    for kind in model.domain.kinds:
        for motion in model.domain.motions:
            rates = np.array([x.rates["goal_based"] for x in table.demos
                              if x.kind == kind and x.motion == motion])
            se = float(np.sqrt(np.sum(rates * (1 - rates) / EXECUTIONS)) / len(rates))
            p = predicted[kind][motion]["goal_based"]
            cells.append({"kind": kind, "motion": motion, "predicted": p,
                          "executed": float(rates.mean()), "se": se,
                          "within_2se": bool(abs(rates.mean() - p) <= 2 * se)})
    prior = model.prior if isinstance(model.prior, str) else f"{model.prior:.3g}"
    print(f"\n{label}: prior {prior}, ECE {rel.ece:.3f} over {rel.total} runs "
          f"({table.runs} run now); goal-based cells within 2 s.e.: "
          f"{sum(c['within_2se'] for c in cells)}/{len(cells)}")
    print(f"  noise floor (ECE of a perfectly calibrated predictor, these {len(pred)} groups of "
          f"{EXECUTIONS}): {floor.mean:.3f}, 95% {floor.upper:.3f}; P(floor >= measured) "
          f"{floor.p_value:.3f}; debiased calibration error {debiased:.3f}")
    for c in cells:
        print(f"  {c['kind']:8s} {c['motion']:6s} predicted {c['predicted']:.3f} executed "
              f"{c['executed']:.3f} s.e. {c['se']:.3f} "
              f"{'within' if c['within_2se'] else 'OUTSIDE'}")
    return {"prior": model.prior, "ece": rel.ece, "runs": rel.total, "cells": cells,
            "noise_floor": floor.mean, "noise_floor_95": floor.upper,
            "p_value": floor.p_value, "debiased_error": debiased}


def _replayed(bank: Bank, n_seeds: int) -> dict:
    """The ECE of the executed check replayed on the bank, by trials per row and prior."""
    print(f"\nreplayed on the bank ({n_seeds} seeds, {EXECUTIONS} held-out executions per "
          "group): ECE mean ± s.e. (noise floor), share of seeds <= 0.05")
    out = {}
    for per_row in REPLAY_PER_ROW:
        for prior in (0.0, "eb", AIMED):
            r = replayed_ece(bank, per_row=per_row, seeds=range(n_seeds),
                             executions=EXECUTIONS, prior=prior)
            se = r.ece.std(ddof=1) / np.sqrt(len(r.ece)) if len(r.ece) > 1 else 0.0
            print(f"  {per_row:3d} per row, prior {prior!s:5s}: ECE {r.ece.mean():.3f} ± "
                  f"{se:.3f} (floor {r.floor.mean():.3f}), {r.share_within:.0%} <= 0.05")
            out[f"{per_row} per row, prior {prior}"] = {
                "ece": float(r.ece.mean()), "se": float(se),
                "floor": float(r.floor.mean()), "share_within": r.share_within}
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0], allow_abbrev=False)
    p.add_argument("--bank", type=Path, default=HERE / "cache" / "exploration-bank.jsonl")
    p.add_argument("--runs", type=Path, default=HERE / "cache" / "executed40" / "runs.jsonl")
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--objective", default=DEFAULT_OBJECTIVE)
    p.add_argument("--out", type=Path, default=HERE / "out" / "executed_check.json")
    p.add_argument("--replay-seeds", type=int, default=100, help="0 skips the replay")
    p.add_argument("--belief", default=DEFAULT_BELIEF,
                   help="the directed planner's belief: 'aimed' (default) or a pseudo-count")
    args = p.parse_args()
    domain = Domain.default()
    belief = args.belief if args.belief == AIMED else float(args.belief)
    with open(args.bank) as fh:
        bank = bank_from_records([json.loads(line) for line in fh if line.strip()], domain)
    results = {}
    args.runs.parent.mkdir(parents=True, exist_ok=True)
    with RunCache(args.runs) as cache:
        per_row = BUDGET // int(bank.rows.sum())
        for name, counts in ((f"uniform {per_row} per row", _uniform(bank, per_row)),
                             (f"directed ({args.objective}, belief {args.belief}) {BUDGET}",
                              _directed(bank, args.objective, belief))):
            for prior in (0.0, fit_prior(counts), AIMED):
                label = f"{name}, prior {'0' if prior == 0 else prior if prior == AIMED else 'eb'}"
                results[label] = check(Model.from_counts(counts, domain, prior), cache,
                                       args.workers, label)
    if args.replay_seeds > 0:  # 0: skip the replay
        results["replayed"] = _replayed(bank, args.replay_seeds)
    from likeme.base.files import write_atomic

    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(args.out, json.dumps(results, indent=1) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
