"""Exploration study: uniform (the paper's N trials per row) vs directed exploration, and
calibration on held-out simulator trials.

1. A bank: a large uniform exploration on the simulator (default 100 trials per kind,
   table state and action, 3600 trials), cached in a resumable log (run it once; `nice`).
2. The study replays the bank (likeme.experiments.exploration): every seed draws each
   row's trials in its own order; decision accuracy against the reference model (the whole
   bank) and goal-based success on the bank's world, against the total number of trials.
3. Calibration on held-out trials (likeme.experiments.holdout): models learned from 10
   trials per row predict the bank's other trials of the same rows.

Full size (what docs/results.md reports):

    nice -n 10 .venv/bin/python benchmarks/exploration.py --bank-trials 100 --seeds 20
    nice -n 10 .venv/bin/python benchmarks/exploration.py --seeds 20 --objective success

Prints the tables and the targets (directed with at most half the paper's budget reaches the
accuracy uniform reaches with the paper's 10 per row; ECE <= 0.05 at 10 per row) as
measured, and writes the figure (--figure).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from likeme.base.files import write_atomic
from likeme.core import Domain
from likeme.core.learning.aimed_prior import AIMED
from likeme.core.uncertainty.objectives import DEFAULT_OBJECTIVE
from likeme.experiments.exploration import bank_from_records, study, study_figure, study_table
from likeme.experiments.holdout import holdout
from likeme.loops.explore import ExecutorSettings, ExploreSettings, explore
from likeme.loops.explore.directed import DEFAULT_BELIEF

HERE = Path(__file__).resolve().parent
PAPER_PER_ROW = 10  # the paper's trials per (kind, state, action)


def _bank(args: argparse.Namespace):
    start = time.perf_counter()
    result = explore(settings=ExploreSettings(log=args.bank, kinds=args.kinds,
                                              trials=args.bank_trials, seed=args.bank_seed,
                                              progress=not args.quiet),
                     executor=ExecutorSettings(workers=args.workers))
    print(f"bank: {len(result.records)} simulator trials ({result.ran} run now in "
          f"{time.perf_counter() - start:.0f} s, {result.reused} reused) in {args.bank}")
    return bank_from_records(result.records, Domain.default())


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0], allow_abbrev=False)
    p.add_argument("--bank", type=Path, default=HERE / "cache" / "exploration-bank.jsonl")
    p.add_argument("--bank-trials", type=int, default=100)
    p.add_argument("--bank-seed", type=int, default=1000)
    p.add_argument("--kinds", nargs="+", default=None)
    p.add_argument("--seeds", type=int, default=20)
    p.add_argument("--first-seed", type=int, default=0,
                   help="seeds FIRST .. FIRST + SEEDS - 1 (e.g. seeds no choice was tuned on)")
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--figure", type=Path, default=HERE / "out" / "exploration.png")
    p.add_argument("--objective", default=DEFAULT_OBJECTIVE,
                   help="directed: success|correct|thompson")
    p.add_argument("--belief", default=DEFAULT_BELIEF,
                   help="directed: the choices' prior, a pseudo-count or 'aimed' (default)")
    p.add_argument("--no-holdout", action="store_true", help="skip the held-out calibration")
    p.add_argument("--quiet", action="store_true")
    args = p.parse_args()
    bank = _bank(args)
    seeds = tuple(range(args.first_seed, args.first_seed + args.seeds))
    start = time.perf_counter()
    belief = args.belief if args.belief == AIMED else float(args.belief)
    result = study(bank, seeds=seeds, objective=args.objective, belief=belief)
    n_rows = int(bank.rows.sum())
    print(f"\nstudy: {len(seeds)} seeds ({seeds[0]}..{seeds[-1]}) over {n_rows} rows, "
          f"{time.perf_counter() - start:.1f} s; directed for {args.objective!r} with belief "
          f"{belief}; decision "
          f"prior {result.prior:g} (prior 0: the paper's estimates)\n")
    print(study_table(result))
    budgets = result.budgets.tolist()
    paper = PAPER_PER_ROW * n_rows
    if paper in budgets:
        j = budgets.index(paper)
        # uniform: the better of its two decision priors; directed: decided as the paper
        # does (prior 0), fixed in advance
        reference = max(result.mean("accuracy", "uniform")[j],
                        result.mean("accuracy", "uniform, prior 0")[j])
        directed = result.mean("accuracy", "directed, prior 0")
        reach = [b for b, a in zip(budgets, directed, strict=True) if a >= reference]
        first = reach[0] if reach else None
        print(f"target: uniform reaches accuracy {reference:.3f} with {paper} trials; directed "
              f"first reaches it with {first} trials"
              + ("" if first is None else f" ({first / paper:.0%} of the budget)")
              + f": {'MET' if first is not None and first <= paper // 2 else 'NOT MET'} "
                f"(target <= {paper // 2})")
        if paper // 2 in budgets and len(seeds) > 1:  # the same comparison, seed by seed
            best = max(("uniform", "uniform, prior 0"),
                       key=lambda n: result.mean("accuracy", n)[j])
            diff = (result.accuracy["directed, prior 0"][:, budgets.index(paper // 2)]
                    - result.accuracy[best][:, j])
            print(f"paired, seed by seed: directed at {paper // 2} - {best} at {paper} = "
                  f"{diff.mean():+.4f} +- {diff.std(ddof=1) / np.sqrt(len(diff)):.4f} "
                  f"(mean +- s.e., {len(diff)} seeds)")
    study_figure(result, args.figure)
    print(f"wrote {args.figure}")
    if args.no_holdout:
        return
    print("\ncalibration on held-out bank trials, 10 trials per row:")
    rows = {}
    for label, kw in (("uniform, prior 0 (paper)", {}), ("uniform, prior 0.5", {"prior": 0.5}),
                      ("directed, prior 0.5", {"prior": 0.5, "directed_prior": 0.5})):
        h = holdout(bank, per_row=PAPER_PER_ROW, seeds=seeds, **kw)
        cells = {}
        for c in h.cells:
            cells.setdefault(c["kind"], []).append(c["executed"] - c["predicted"])
        gaps = ", ".join(f"{k} {np.mean(v):+.3f}" for k, v in cells.items())
        print(f"  {label}: ECE {h.reliability.ece:.3f} over {h.reliability.total} held-out "
              f"runs; goal-based cells within 2 s.e. {h.within_2se:.0%}; mean executed - "
              f"predicted per kind: {gaps}")
        rows[label] = {"ece": h.reliability.ece, "within_2se": h.within_2se}
    out = args.figure.with_suffix(".json")
    write_atomic(out, json.dumps({"budgets": budgets, "accuracy": {
        k: v.mean(axis=0).tolist() for k, v in result.accuracy.items()}, "success": {
        k: v.mean(axis=0).tolist() for k, v in result.success.items()}, "holdout": rows},
        indent=1) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
