"""Calibrate the simulated tabletop against the real Gambit robot's outcomes.

For every object kind and each of the 12 table-start (state, action) pairs, run
``--trials`` seeded trials in the simulator and compare the distribution of final
states with the robot's row (``likeme/data/gambit.csv``, 10 trials each) by total-
variation distance. Prints the rows and, per kind, the mean distance (target <= 0.2).

    .venv/bin/python benchmarks/calibration.py --trials 30 --workers 2
    python benchmarks/calibration.py --trials 100 --workers 64 --executor ray --address auto
"""

from __future__ import annotations

import argparse
import csv
import time
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

from likeme.loops.explore import ExecutorSettings, make_executor
from likeme.world import Tabletop

STATES = ("left", "right", "off_table")
ACTIONS = ("place_left", "place_right", "place_off_table", "push_left", "push_right",
           "push_off_table")
KINDS = ("pear", "lemon", "chicken")
GAMBIT = Path(__file__).resolve().parents[1] / "likeme" / "data" / "gambit.csv"


def robot_rows() -> dict[tuple[str, str, str], np.ndarray]:
    rows: dict[tuple[str, str, str], np.ndarray] = {}
    with open(GAMBIT, newline="") as fh:
        for r in csv.DictReader(fh):
            key = (r["kind"], r["state"], r["action"])
            rows.setdefault(key, np.zeros(3))[STATES.index(r["next_state"])] += int(r["count"])
    return rows


def _trial(table: Any, kind: str, state: str, action: str,
           seed: int) -> tuple[str, str, str, str, str | None]:
    table.reset({"obj": (kind, state)}, seed=seed)
    out = table.act("obj", action)
    return kind, state, action, out.final_state, out.reason


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("--trials", type=int, default=30)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--executor", default="local", help="local (default) or ray")
    ap.add_argument("--address", default=None, help="a Ray cluster to join (ray only)")
    ap.add_argument("--kinds", nargs="+", default=list(KINDS))
    ap.add_argument("--seed", type=int, default=0, help="offset of the trial seeds")
    args = ap.parse_args()
    jobs = [(k, s, a, args.seed + 1000 * i + t)
            for i, (k, s, a) in enumerate((k, s, a) for k in args.kinds
                                          for s in ("left", "right") for a in ACTIONS)
            for t in range(args.trials)]
    t0 = time.perf_counter()
    settings = ExecutorSettings(kind=args.executor, workers=args.workers, address=args.address)
    with make_executor(Tabletop, settings) as pool:
        results = [r for _, r in pool.run(_trial, jobs)]
    wall = time.perf_counter() - t0
    sims: dict[tuple[str, str, str], Counter] = {}
    reasons: dict[tuple[str, str, str], Counter] = {}
    for kind, state, action, final, reason in results:
        sims.setdefault((kind, state, action), Counter())[final] += 1
        reasons.setdefault((kind, state, action), Counter())[reason or "ok"] += 1
    robot = robot_rows()
    print(f"{'kind':8} {'state':6} {'action':16} {'robot L/R/O':>14} {'sim L/R/O':>14}  "
          "TV   reasons")
    summary = []
    for kind in args.kinds:
        tvs = []
        for state in ("left", "right"):
            for action in ACTIONS:
                key = (kind, state, action)
                r = robot[key] / robot[key].sum()
                c = sims[key]
                s = np.array([c[x] for x in STATES], dtype=float) / sum(c.values())
                tv = 0.5 * float(np.abs(r - s).sum())
                tvs.append(tv)
                why = " ".join(f"{k}:{v}" for k, v in sorted(reasons[key].items()))
                print(f"{kind:8} {state:6} {action:16} {_fmt(r):>14} {_fmt(s):>14}  "
                      f"{tv:.2f} {why}")
        summary.append((kind, float(np.mean(tvs))))
    print()
    print(f"{'kind':8} mean TV (12 table-start pairs, {args.trials} trials each; target <= 0.2)")
    for kind, tv in summary:
        print(f"{kind:8} {tv:.3f} {'ok' if tv <= 0.2 else 'ABOVE TARGET'}")
    print(f"\n{len(jobs)} trials in {wall:.1f} s wall on {args.workers} {args.executor} "
          "workers")
    return 0


def _fmt(p: np.ndarray) -> str:
    return "/".join(f"{v:.2f}" for v in p)


if __name__ == "__main__":
    raise SystemExit(main())
