"""``likeme evaluate MODEL``: the paper's Table I -- hypothetical success rates of
trajectory, goal-based and interactive goal-based imitation."""

from __future__ import annotations

import argparse
import json

from likeme.commands import belief
from likeme.commands.show import table
from likeme.core import APPROACHES, check_tau, demonstrations, evaluate, load_model

__all__ = ["HELP", "add_arguments", "run"]

HELP = "Table I: predicted success of trajectory, goal-based and interactive imitation"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("model", metavar="MODEL", help="model file written by `likeme learn`")
    parser.add_argument("--tau", default="0.5", metavar="T",
                        help="interactive mode asks the human when P(success) < T (default 0.5)")
    belief.add_arguments(parser)
    parser.add_argument("--json", action="store_true",
                        help='print {"tau": T, "rates": {kind: {motion: {approach: rate}}}}')


def run(args: argparse.Namespace) -> int:
    tau = check_tau(args.tau, name="--tau")
    prior, confidence = belief.check(args)
    model = belief.with_prior(load_model(args.model), prior)
    rates = evaluate(model, tau=tau, confidence=confidence)
    if args.json:
        print(json.dumps({"tau": tau, "confidence": confidence, "prior": model.prior,
                          "rates": rates}))
        return 0
    d = model.domain
    demos = ", ".join(f"{i}->{f}" for i, f in demonstrations(d))
    level = "" if confidence is None else f"; interactive also asks when unsure at {confidence:g}"
    print(f"Table I: hypothetical success rates (mean over demonstrations {demos}; "
          f"tau = {tau:g}{level})")
    rows = [[motion, kind, *(rates[kind][motion][a] for a in APPROACHES)]
            for motion in d.motions for kind in d.kinds if motion in rates[kind]]
    print(table(["demonstration", "kind", *APPROACHES], rows))
    return 0
