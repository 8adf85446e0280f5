"""Speed of each arm's skills on the simulated tabletop, one core, the Gambit arm as peer.

For every arm (``--arms``, default all of ``likeme.world.arms``), in this one process:
``--trials`` seeded trials of every kind, table start state and action of the domain
(the paper's by default). Prints, per arm and skill, simulated seconds per CPU second
of this process (target >= 30: a skill runs 30x faster than real time on one core),
the share of the skill's wall time spent in inverse kinematics (target < 25 %), and the
arm's speed relative to the Gambit arm's.

    .venv/bin/python benchmarks/arms.py --trials 2 [--arms panda jaco] [--domain FILE]
"""

from __future__ import annotations

import argparse
import time
from collections import defaultdict

from likeme.world import Tabletop
from likeme.world.arms import ARM_NAMES, DEFAULT_ARM

TARGET_REALTIME = 30.0  # [x] simulated seconds per CPU second, per skill
TARGET_IK_SHARE = 0.25  # IK's share of a skill's wall time


def measure(arm: str, *, trials: int, domain: str | None) -> dict[str, dict[str, float]]:
    """{skill: {"sim", "cpu", "wall", "ik"}} summed over the trials [s]."""
    table = Tabletop(domain=domain, arm=arm)
    spec = table.domain
    sums: dict[str, dict[str, float]] = defaultdict(lambda: defaultdict(float))
    starts = [s for s in spec.domain.start_states if spec.regions[s].on_table]
    n = 0
    for kind in spec.domain.kinds:
        for state in starts:
            for action, act in spec.actions.items():
                for _ in range(trials):
                    n += 1
                    table.reset({"obj": (kind, state)}, seed=7919 * n)
                    ik0, cpu0 = table.ik_seconds, time.process_time()
                    out = table.act("obj", action)
                    row = sums[str(act.skill)]
                    row["cpu"] += time.process_time() - cpu0
                    row["sim"] += out.sim_seconds
                    row["wall"] += out.wall_seconds
                    row["ik"] += table.ik_seconds - ik0
    table.close()
    return {k: dict(v) for k, v in sums.items()}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("--trials", type=int, default=2, help="trials per kind, state, action")
    ap.add_argument("--arms", nargs="+", default=list(ARM_NAMES), metavar="ARM")
    ap.add_argument("--domain", default=None, help="domain file (default: the paper's)")
    args = ap.parse_args()
    arms = [DEFAULT_ARM, *[a for a in args.arms if a != DEFAULT_ARM]]
    results = {arm: measure(arm, trials=args.trials, domain=args.domain) for arm in arms}
    peer = results[DEFAULT_ARM]
    ok = True
    print(f"{'arm':8} {'skill':8} {'x real time (CPU)':>18} {'IK share':>9} {'vs gambit':>10}")
    for arm, rows in results.items():
        for skill, r in rows.items():
            speed = r["sim"] / r["cpu"]
            share = r["ik"] / r["wall"]
            rel = speed / (peer[skill]["sim"] / peer[skill]["cpu"]) if skill in peer else 1.0
            ok &= speed >= TARGET_REALTIME and share < TARGET_IK_SHARE
            print(f"{arm:8} {skill:8} {speed:17.1f}x {share:8.1%} {rel:9.2f}x")
    print(f"targets: >= {TARGET_REALTIME:g}x real time per skill on one core, IK < "
          f"{TARGET_IK_SHARE:.0%} of a skill's time: {'met' if ok else 'NOT met'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
