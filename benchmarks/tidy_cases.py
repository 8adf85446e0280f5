"""The tidy-up experiment on the scripted robot (no physics: the Gambit robot's own counts
drive its actions; its ray-cast camera drives every decision), many seeded cases.

    .venv/bin/python benchmarks/tidy_cases.py [--cases 100] [--width 320] [--out DIR]

Prints the scripted-robot table of docs/results.md ("The tidy-up"); ``--out`` also writes
tidy.json and tidy.png there. The simulator's run is ``likeme reproduce --tidy N``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from likeme.core import Costs, learn
from likeme.core.tidying.rules import RuleSet
from likeme.experiments.tidy_report import tidy_experiment, write_tidy
from likeme.perception.frames import look_at
from likeme.spec import load_domain
from likeme.testing import ScriptedRobot

TIDY = Path(__file__).resolve().parents[1] / "examples" / "domains" / "tidy.toml"


def main() -> None:
    parser = argparse.ArgumentParser(allow_abbrev=False)
    parser.add_argument("--cases", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default=None)
    parser.add_argument("--width", type=int, default=None,
                        help="camera image width [px] (default: the scripted robot's 160; "
                             "height 3/4 of it, focal length scaled alike)")
    args = parser.parse_args()
    camera = None
    if args.width is not None:  # the scripted robot's camera at another resolution
        scale = args.width / 160
        camera = look_at((-0.5, 0.0, 1.5), (0.0, 0.0, 0.0), up=(1, 0, 0), width=args.width,
                         height=args.width * 3 // 4, fx=131.25 * scale, fy=131.25 * scale,
                         table_radius=load_domain(TIDY).table.radius)
    robot = ScriptedRobot(domain=TIDY, counts="gambit", camera=camera)
    spec = robot.domain
    model = learn("gambit", domain=spec.domain)
    rules = RuleSet.from_dict(spec.domain, spec.rules, where=spec.source)
    costs = Costs.from_mapping({**spec.costs, "horizon": spec.horizon or 1},
                               actions=model.domain.actions)
    start = time.perf_counter()
    s = tidy_experiment(model, lambda: robot, rules, cases=args.cases, seed=args.seed,
                        costs=costs)
    print(f"{args.cases} cases in {time.perf_counter() - start:.0f} s")
    print("| approach | completed | help requests / case | own actions / case |")
    print("|---|---|---|---|")
    for a in s.completion:
        print(f"| {a} | {s.completion[a]:.2f} | {s.helps[a]:.2f} | {s.actions[a]:.2f} |")
    print(f"predicted {s.predicted:.3f}, executed {s.executed:.3f} (se {s.se:.3f})")
    print("rule accuracy by moves:", {m: f"{c}/{n}" for m, (c, n) in s.rule_accuracy.items()},
          f"; one rule explains, >= 2 moves: {s.unambiguous[0]}/{s.unambiguous[1]}")
    print(f"states from: {s.sources}; camera vs ground truth disagreed on "
          f"{s.disagreements} steps")
    if args.out:
        Path(args.out).mkdir(parents=True, exist_ok=True)
        print(write_tidy(args.out, s))


if __name__ == "__main__":
    main()
