"""``likeme infer MODEL --kind K --from S --to S``: infer the goal of a demonstration and
decide: act (which action, and the plan after it) or ask the human."""

from __future__ import annotations

import argparse
import json
from collections.abc import Mapping
from typing import Any

from likeme.commands import belief
from likeme.commands.costflags import add_cost_arguments, costs_from_args
from likeme.commands.show import table
from likeme.core import Costs, DataError, DomainError, Model, Plan, Planner, decide, load_model
from likeme.core.decisions.pursuit import infer_goal

__all__ = ["HELP", "add_arguments", "run", "describe", "plan_words"]

HELP = "infer a demonstration's goal and decide: act (which action, which plan) or ask"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("model", metavar="MODEL", help="model file written by `likeme learn`")
    parser.add_argument("--kind", help="object kind, e.g. pear")
    parser.add_argument("--from", dest="initial", metavar="S",
                        help="state where the demonstration started (or a position X,Y [m] "
                             "with a continuous model)")
    parser.add_argument("--to", dest="final", metavar="S",
                        help="state where the demonstration ended (or a position X,Y [m])")
    parser.add_argument("--scene", default=None, metavar="SCENE.json",
                        help="instead of --kind/--from/--to: a demonstration of several "
                             "objects; prints the rule posterior and the plan that finishes "
                             "the job (rules from --domain's [rules], else one per goal)")
    parser.add_argument("--current", default=None, metavar="S",
                        help="state of the robot's object (default: the --from state)")
    parser.add_argument("--domain", default=None, metavar="FILE",
                        help="domain file whose [costs] and horizon are the defaults")
    add_cost_arguments(parser)
    belief.add_arguments(parser)
    parser.add_argument("--robot-from", dest="robot_from", default=None, metavar="X,Y",
                        help="with positions: where the robot's own object is [m] (default: "
                             "--from)")
    parser.add_argument("--tolerance", default=None, metavar="R",
                        help="with positions: the goal's radius [m] (default 0.03)")
    parser.add_argument("--json", action="store_true", help="print the decision as JSON")


def plan_words(p: Plan) -> str:
    """The plan in a sentence, e.g. "push_right to centre, then push_right to right; ask if
    the 1st push_right leaves it in left; P = 0.56 by itself"."""
    if p.done:
        return f"nothing to do: the {p.kind} already is in {p.target}"
    if p.ask:
        why = {"impossible": f"no action of mine reaches {p.target} from {p.current} "
                             f"within {p.costs.horizon} step(s)",
               "unexplored": f"{p.action} was never tried from {p.current}",
               "uncertain": f"asking is worth more than acting (P = {p.p_act:.2f} if I act)"}
        return f"ask the human ({p.reason}: {why[p.reason]})"
    moves, contingencies = [], []
    for n, (step, nxt) in enumerate(zip(p.line, p.line[1:], strict=False), start=1):
        moves.append(step["action"] + (f" to {nxt['state']}" if nxt["state"] != step["state"]
                                       else " again"))
        for state, then in step["then"].items():
            if state == nxt["state"] or then["do"] not in ("act", "ask"):
                continue
            what = "ask" if then["do"] == "ask" else then["action"]
            contingencies.append(f"{what} if the {_ordinal(n)} {step['action']} leaves it "
                                 f"in {state}")
    if p.line[-1]["do"] == "ask":
        moves.append("ask the human")
    tail = f"P = {p.p_self:.2f} by itself"
    if p.p_ask > 0:
        tail += f", {p.p_ask:.2f} by asking"
    tail += f"; {p.expected_actions:.1f} actions expected"
    return "; ".join([", then ".join(moves), *contingencies, tail])


def _ordinal(n: int) -> str:
    return {1: "1st", 2: "2nd", 3: "3rd"}.get(n, f"{n}th")


def describe(result: dict[str, Any], p: Plan | None) -> str:
    """The decision as a short human-readable report."""
    r = result
    lines = [f"{r['kind']}: demonstrated {r['initial']} -> {r['final']}; robot's object is "
             f"{r['current']}", ""]
    title = "P(goal | demonstration)" + (f", plans of {r['horizon']} steps"
                                         if r["horizon"] > 1 else "")
    lines.append(table(["goal", title, ""], [[g, x, "*" if g == r["goal"] else ""]
                                             for g, x in r["goal_posterior"].items()]))
    if r["action_posterior"] is not None:
        lines += ["", table(["action", f"P(action | {r['current']}, goal={r['goal']})", ""],
                            [[a, x, "*" if a == r["action"] else ""]
                             for a, x in r["action_posterior"].items()])]
    lines.append("")
    if r.get("reason") == "unsure":
        lines.append(f"decision: ask the human (unsure: P(success) = {r['p_success']:.4f} >= "
                     f"tau = {r['tau']:g}, but its {r['confidence']:g} lower bound "
                     f"{r['p_lower']:.4f} is not: more trials of {r['action']} from "
                     f"{r['current']} would settle it)")
        return "\n".join(lines)
    lines.append("decision: " + _verdict(r["final"], p)
                 + ("" if r.get("p_lower") is None or r["ask_human"] else
                    f"; its {r['confidence']:g} lower bound {r['p_lower']:.4f} clears tau too"))
    if p is not None and not p.done and not p.ask:
        lines.append(f"plan: {plan_words(p)}")
    return "\n".join(lines)


def _verdict(final: str, p: Plan | None) -> str:
    if p is None:
        return f"ask the human (impossible: no goal aims at {final})"
    if p.done:
        return plan_words(p)
    if p.ask and p.reason != "uncertain":
        return plan_words(p)
    sign = "<" if p.ask else ">="
    paper = p.costs.horizon == 1 and not p.costs.act_default and not any(p.costs.act.values())
    how = (f"P(success) = {p.p_act:.4f} {sign} tau = {p.costs.tau:g}" if paper else
           f"expected utility {p.expected_utility:.4f} "
           f"{'= asking' if p.ask else 'vs asking ' + format(p.costs.reward - p.costs.ask, '.4f')}")
    return f"{'ask the human' if p.ask else p.action} ({p.reason}: {how})"


def _decision(model: Model, args: argparse.Namespace, costs: Costs,
              confidence: float | None = None) -> tuple[dict, Plan | None]:
    d = model.domain
    current = args.current or args.initial
    x = None
    if costs.horizon == 1:  # the paper's goal inference and action posterior
        x = decide(model, kind=args.kind, initial=args.initial, final=args.final,
                   tau=costs.tau, current=current, confidence=confidence)
        posterior, goal, action_post = x.goal_posterior, x.goal, x.action_posterior
    else:
        d.index("kind", args.kind, where="--kind")
        d.index("state", current, where="--current")
        posterior, goal = infer_goal(model, kind=args.kind, initial=args.initial,
                                     final=args.final, horizon=costs.horizon)
        action_post = None
    p = None if goal is None else Planner(model).plan(kind=args.kind, current=current,
                                                      goal=goal, costs=costs)
    result = {"kind": args.kind, "initial": args.initial, "final": args.final,
              "current": current, "goal": goal, "goal_posterior": posterior,
              "action": None if p is None else p.action, "action_posterior": action_post,
              "p_success": 0.0 if p is None else p.p_act,
              "ask_human": True if p is None else p.ask,
              "reason": "impossible" if p is None else p.reason, "tau": costs.tau,
              "horizon": costs.horizon, "p_lower": None, "confidence": confidence}
    # the credible bound (likeme.core.uncertainty.posterior)
    if x is not None and confidence is not None:
        result["p_lower"] = x.p_lower
        if x.reason == "unsure" and not result["ask_human"]:
            result["ask_human"], result["reason"] = True, "unsure"
    return result, p


def run(args: argparse.Namespace) -> int:
    from likeme.commands import infer_place  # noqa: PLC0415 (positions: likeme.continuous)

    if infer_place.is_position(args.initial):
        return infer_place.run(args)
    prior, confidence = belief.check(args)
    model = belief.with_prior(load_model(args.model), prior)
    file_costs: Mapping[str, Any] = {}
    file_horizon, file_rules = None, None
    if args.domain is not None:
        from likeme.spec import load_domain  # noqa: PLC0415 (only with --domain)

        spec = load_domain(args.domain)
        if spec.domain != model.domain:
            raise DomainError(f"{args.domain}: this domain is not the model's ({args.model}); "
                              "learn the model on it, or drop --domain")
        file_costs, file_horizon, file_rules = spec.costs, spec.horizon, spec.rules
    costs = costs_from_args(args, actions=model.domain.actions, file_costs=file_costs,
                            file_horizon=file_horizon)
    if confidence is not None and costs.horizon != 1:
        raise DataError("--confidence bounds one action's success: use it with --horizon 1")
    if args.scene is not None:
        if any(x is not None for x in (args.kind, args.initial, args.final, args.current)):
            raise DataError("--scene replaces --kind, --from, --to and --current: give one or "
                            "the other")
        from likeme.commands.scene_infer import infer_scene, print_scene  # noqa: PLC0415

        print_scene(infer_scene(model, args.scene, raw_rules=file_rules, costs=costs),
                    as_json=args.json)
        return 0
    missing = [f for f, v in (("--kind", args.kind), ("--from", args.initial),
                              ("--to", args.final)) if v is None]
    if missing:
        raise DataError(f"give {', '.join(missing)} (or --scene SCENE.json)")
    result, p = _decision(model, args, costs, confidence)
    if args.json:
        result["plan"] = None if p is None else p.to_dict()
        if result["action_posterior"] is None:
            result["action_posterior"] = {}
        print(json.dumps(result))
    else:
        print(describe(result, p))
    return 0
