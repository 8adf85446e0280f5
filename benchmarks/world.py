"""Speed of the simulated tabletop (issue 3 targets on a 2-core machine).

Prints, for one full round of the paper's experiment (3 kinds x 2 table states x 6
actions x ``--trials`` trials, 360 trials by default) run on ``--workers`` processes:
simulated seconds per wall second for each skill (target >= 40; also per CPU second of
the worker, which other load on the machine does not change), the share of the
skills' wall time spent in inverse kinematics (target < 25 %), and the round's wall
time (target <= 180 s); then raw physics steps per second.

    .venv/bin/python benchmarks/world.py --trials 10 --workers 2 [--executor ray]
"""

from __future__ import annotations

import argparse
import time
from typing import Any

from likeme.loops.explore import ExecutorSettings, make_executor
from likeme.world import Tabletop

ACTIONS = ("place_left", "place_right", "place_off_table", "push_left", "push_right",
           "push_off_table")


def _trial(table: Any, kind: str, state: str, action: str,
           seed: int) -> tuple[str, float, float, float, float, float]:
    t0 = time.perf_counter()
    table.reset({"obj": (kind, state)}, seed=seed)
    reset_wall = time.perf_counter() - t0
    ik0, cpu0 = table.ik_seconds, time.process_time()
    out = table.act("obj", action)
    cpu = time.process_time() - cpu0
    return action, out.sim_seconds, out.wall_seconds, table.ik_seconds - ik0, reset_wall, cpu


def physics_steps_per_second(steps: int = 20000) -> float:
    import mujoco

    table = Tabletop()
    table.reset({"obj": ("chicken", "left")}, seed=0)
    t0 = time.perf_counter()
    for _ in range(steps):
        mujoco.mj_step(table.model, table.data)
    return steps / (time.perf_counter() - t0)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("--trials", type=int, default=10)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--executor", default="local", help="local (default) or ray")
    ap.add_argument("--address", default=None, help="a Ray cluster to join (ray only)")
    args = ap.parse_args()
    jobs = [(k, s, a, 7919 * i + t) for i, (k, s, a) in enumerate(
        (k, s, a) for k in ("pear", "lemon", "chicken") for s in ("left", "right")
        for a in ACTIONS) for t in range(args.trials)]
    t0 = time.perf_counter()
    settings = ExecutorSettings(kind=args.executor, workers=args.workers, address=args.address)
    with make_executor(Tabletop, settings) as pool:
        results = [r for _, r in sorted(pool.run(_trial, jobs))]
    round_wall = time.perf_counter() - t0
    print(f"{'skill':16} {'trials':>6} {'sim s':>8} {'wall s':>8} {'x real time':>11} "
          f"{'(per CPU s)':>11} {'IK share':>8}")
    total_wall = total_ik = 0.0
    for action in ACTIONS:
        rows = [r for r in results if r[0] == action]
        sim, wall, ik, cpu = (sum(r[i] for r in rows) for i in (1, 2, 3, 5))
        total_wall += wall
        total_ik += ik
        print(f"{action:16} {len(rows):6d} {sim:8.1f} {wall:8.2f} {sim / wall:11.1f} "
              f"{sim / cpu:11.1f} {ik / wall:8.1%}")
    resets = sum(r[4] for r in results)
    print(f"\nIK share of all skill wall time: {total_ik / total_wall:.1%}  (target < 25 %)")
    print(f"reset wall time: {resets / len(results) * 1e3:.1f} ms per trial")
    print(f"one round ({len(jobs)} trials) on {args.workers} {args.executor} workers: "
          f"{round_wall:.1f} s wall "
          "(target <= 180 s)")
    print(f"physics: {physics_steps_per_second():,.0f} steps/s (one core, arm + one object)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
