"""``likeme infer MODEL --kind K --from S --to S``: infer the goal of a demonstration and
decide (Algorithm 2): the action, its chance of success, act or ask."""

from __future__ import annotations

import argparse
import json

from likeme.commands import belief
from likeme.commands.show import table
from likeme.core import Decision, check_tau, decide, load_model

__all__ = ["HELP", "add_arguments", "run", "describe"]

HELP = "infer a demonstration's goal and decide: act (which action) or ask the human"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("model", metavar="MODEL", help="model file written by `likeme learn`")
    parser.add_argument("--kind", required=True, help="object kind, e.g. pear")
    parser.add_argument("--from", dest="initial", required=True, metavar="S",
                        help="state where the demonstration started")
    parser.add_argument("--to", dest="final", required=True, metavar="S",
                        help="state where the demonstration ended")
    parser.add_argument("--current", default=None, metavar="S",
                        help="state of the robot's object (default: the --from state)")
    parser.add_argument("--tau", default="0.5", metavar="T",
                        help="act only if P(success) >= T, else ask the human (default 0.5)")
    belief.add_arguments(parser)
    parser.add_argument("--json", action="store_true", help="print the decision as JSON")


def describe(d: Decision) -> str:
    """The decision as a short human-readable report."""
    lines = [f"{d.kind}: demonstrated {d.initial} -> {d.final}; robot's object is {d.current}",
             ""]
    lines.append(table(["goal", "P(goal | demonstration)", ""],
                       [[g, p, "*" if g == d.goal else ""] for g, p in d.goal_posterior.items()]))
    lines.append("")
    title = f"P(action | {d.current}, goal={d.goal})"
    lines.append(table(["action", title, ""],
                       [[a, p, "*" if a == d.action else ""]
                        for a, p in d.action_posterior.items()]))
    lines.append("")
    if d.reason == "impossible":
        lines.append(f"decision: ask the human (impossible: no action of the robot reaches "
                     f"{d.goal or d.final} from {d.current})")
    elif d.reason == "unexplored":
        lines.append(f"decision: ask the human (unexplored: {d.action} was never tried from "
                     f"{d.current}; P(success) = {d.p_success:.4f} is the prior's)")
    elif d.reason == "uncertain":
        lines.append(f"decision: ask the human (uncertain: P(success) = {d.p_success:.4f} "
                     f"< tau = {d.tau:g}: a risky outcome)")
    elif d.reason == "unsure":
        lines.append(f"decision: ask the human (unsure: P(success) = {d.p_success:.4f} >= tau "
                     f"= {d.tau:g}, but its {d.confidence:g} lower bound {d.p_lower:.4f} is "
                     f"not: more trials of {d.action} from {d.current} would settle it)")
    else:
        bound = ("" if d.p_lower is None else
                 f", {d.confidence:g} lower bound {d.p_lower:.4f}")
        lines.append(f"decision: {d.action} (confident: P(success) = {d.p_success:.4f}"
                     f"{bound} >= tau = {d.tau:g})")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    tau = check_tau(args.tau)
    prior, confidence = belief.check(args)
    model = belief.with_prior(load_model(args.model), prior)
    d = decide(model, kind=args.kind, initial=args.initial, final=args.final, tau=tau,
               current=args.current, confidence=confidence)
    if args.json:
        print(json.dumps(d.to_dict()))
    else:
        print(describe(d))
    return 0
