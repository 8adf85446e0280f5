"""Trials per second against the number of workers, for the local and the Ray executor.

Runs the same exploration trials (``--kinds`` x the table states x all actions x
``--trials``, real simulator and perception) through ``likeme.loops.explore.make_executor`` for
each executor and each worker count, and prints, per row: the start-up time (workers
started and robots built, measured up to the end of two warm-up trials per worker), the
steady throughput over the measured trials, and its ratio to the local executor with
one worker (in this process) and to the local executor with as many workers. The load
average before and after is printed too: on a shared machine it says how far the
figures are from what an idle one gives.

    nice -n 10 .venv/bin/python benchmarks/executors.py --workers 1 2 --trials 2
    .venv/bin/python benchmarks/executors.py --executors ray --address auto --workers 8 16 32

Without ``--address`` the Ray rows start a private Ray instance each (its start-up is in
the start-up column); ``--address`` joins a running cluster (see docs/tutorials/cluster.md).
"""

from __future__ import annotations

import argparse
import os
import time

from likeme.base.seeds import trial_seed
from likeme.core import Domain
from likeme.loops.explore import ExecutorSettings, make_executor, plan_trials, simulated_robot
from likeme.loops.trial import run_trial

SEED = 0  # the benchmark's base seed: every row runs the same trials


def _jobs(kinds: list[str], trials: int) -> list[tuple]:
    plan = plan_trials(Domain.default(), kinds=kinds, trials=trials)
    return [(spec, trial_seed(SEED, "explore", *spec)) for spec in plan]


def measure(executor: str, workers: int, jobs: list[tuple],
            address: str | None) -> tuple[float, float]:
    """(start-up s, trials per s) of ``jobs`` on ``workers`` robots of ``executor``."""
    warm, timed = jobs[:2 * workers], jobs[2 * workers:]
    start = time.perf_counter()
    settings = ExecutorSettings(kind=executor, workers=workers, address=address)
    with make_executor(simulated_robot, settings) as pool:
        for _ in pool.run(run_trial, warm):
            pass
        startup = time.perf_counter() - start
        start = time.perf_counter()
        done = sum(1 for _ in pool.run(run_trial, timed))
        rate = done / (time.perf_counter() - start)
    return startup, rate


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("--executors", nargs="+", default=["local", "ray"])
    ap.add_argument("--workers", nargs="+", type=int, default=[1, 2])
    ap.add_argument("--kinds", nargs="+", default=["chicken"])
    ap.add_argument("--trials", type=int, default=2,
                    help="trials per kind, state and action (default 2: 24 per row)")
    ap.add_argument("--address", default=None, help="a Ray cluster to join (ray only)")
    args = ap.parse_args()
    jobs = _jobs(args.kinds, args.trials)
    print(f"{len(jobs)} trials per row (the first two per worker are a warm-up); "
          f"{os.cpu_count()} CPUs here; load average before: "
          f"{' '.join(f'{x:.1f}' for x in os.getloadavg())}")
    print(f"{'executor':8} {'workers':>7} {'start-up s':>10} {'trials/s':>9} "
          f"{'x local 1':>9} {'x local n':>9}")
    rates: dict[tuple[str, int], float] = {}
    for executor in args.executors:
        for workers in args.workers:
            address = args.address if executor == "ray" else None
            startup, rate = measure(executor, workers, jobs, address)
            rates[executor, workers] = rate
            base = rates.get(("local", 1))
            same = rates.get(("local", workers))
            print(f"{executor:8} {workers:7d} {startup:10.1f} {rate:9.2f} "
                  f"{rate / base if base else float('nan'):9.2f} "
                  f"{rate / same if same else float('nan'):9.2f}", flush=True)
    print(f"load average after: {' '.join(f'{x:.1f}' for x in os.getloadavg())}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
