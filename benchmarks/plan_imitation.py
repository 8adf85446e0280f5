"""Plans on the simulator: explore the four-region domain, learn, then imitate every
interesting demonstration closed-loop with the planner, and compare the executed outcome
of the goals that need two actions with what the plan predicted.

Per demonstration the human demonstrates once and the robot watches it; then ``--runs``
times, on a fresh seeded scene, the robot perceives its object, plans (``--horizon``
steps, tau from the costs), and executes step by step, re-planning from what it sees.
Predicted: the first plan's P(reaches the goal by itself), P(asks), P(fails), on the model
the robot learned. Executed: the fractions of runs ending so (by the simulator's ground
truth). "Within noise": |executed - predicted| <= 2 binomial standard errors of the runs
(the model's own estimation error, from 10 trials per row, comes on top).

    nice -n 10 .venv/bin/python benchmarks/plan_imitation.py --out plan-report \\
        [--kinds pear] [--trials 10] [--runs 40] [--horizon 2] [--motion push]

Resumable: the exploration log is appended; re-running reuses it.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

from likeme.core import Costs, Planner, demonstrations, learn
from likeme.core.files import write_atomic
from likeme.core.pursuit import infer_goal
from likeme.explore import explore, trial_seed
from likeme.imitate import imitate
from likeme.seen import watch_demonstration
from likeme.spec import load_domain
from likeme.world import Tabletop

DOMAIN = Path(__file__).resolve().parents[1] / "examples" / "domains" / "four-regions.toml"


class FourRegions:
    """A picklable factory of simulated robots on the domain file."""

    def __init__(self, path: str) -> None:
        self.path = path

    def __call__(self) -> Tabletop:
        return Tabletop(domain=self.path)


def _noise(p: float, n: int) -> float:
    return 2.0 * math.sqrt(max(p * (1.0 - p), 1.0 / n) / n)


def run_case(model, robot, spec, *, kind, initial, final, motion, costs, runs, seed):
    seen = watch_demonstration(robot, kind=kind, initial=initial, final=final, motion=motion,
                               seed=trial_seed(seed, "demonstrate", kind, initial, final,
                                               motion))
    episodes = [imitate(model, robot, kind=kind, seen=seen, robot_from=initial, costs=costs,
                        tau=costs.tau, seed=seed, run=m) for m in range(runs)]
    first = episodes[0].plan or {}
    ended = [e.ended for e in episodes]
    by_self = sum(e.success and e.performer == "robot" for e in episodes) / runs
    return {
        "kind": kind, "initial": initial, "final": final, "motion": motion,
        "seen": f"{seen.initial}->{seen.final}", "goal": first.get("goal"),
        "plan": first.get("line"), "now": first.get("now"),
        "expected_actions": first.get("expected_actions"),
        "predicted": {"self": first.get("p_self", 0.0), "ask": first.get("p_ask", 0.0),
                      "fail": first.get("p_fail", 0.0)},
        "executed": {"self": by_self, "ask": ended.count("asked") / runs,
                     "fail": 1.0 - by_self - ended.count("asked") / runs},
        "success": sum(e.success for e in episodes) / runs,
        "actions": [sum(s["do"] == "act" for s in e.steps) for e in episodes],
        "disagreements": sum(s["truth"] is not None and s["truth"] != s["seen"]
                             for e in episodes for s in e.steps),
        "runs": runs,
        "steps": [[{k: st[k] for k in ("steps_left", "state", "do", "action", "seen", "truth")}
                   for st in e.steps] for e in episodes],
    }


def step_table(model, cases: list[dict]) -> list[str]:
    """Every (state, action) the runs executed, by step: the model's P(next state) against
    the executed frequencies (ground truth) -- where the Markov abstraction holds."""
    d = model.domain
    seen: dict[tuple, list[str]] = {}
    for c in cases:
        for steps in c["steps"]:
            for j, st in enumerate(steps):
                if st["do"] == "act":
                    seen.setdefault((c["kind"], j + 1, st["state"], st["action"]), []).append(
                        st["truth"] or st["seen"])
    lines = ["| kind | step | state | action | n | model P(next) | executed |",
             "|---|---|---|---|---|---|---|"]
    for (kind, j, state, action), ends in sorted(seen.items(), key=lambda x: (x[0][1], x[0][2:])):
        row = model.transitions.proba(kind, state, action)
        fmt = lambda dist: ", ".join(f"{s} {p:.2f}" for s, p in dist.items() if p)  # noqa: E731
        freq = {s: ends.count(s) / len(ends) for s in d.states}
        lines.append(f"| {kind} | {j} | {state} | {action} | {len(ends)} | {fmt(row)} | "
                     f"{fmt(freq)} |")
    return lines


def report(model, cases: list[dict], minutes: float, args) -> str:
    lines = [f"# Plans on the simulator ({DOMAIN.name}, H = {args.horizon}, "
             f"{args.trials} trials per row, {args.runs} runs per case, {minutes:.1f} min)", "",
             "| kind | demo | plan now | E[actions] | by itself: predicted / executed | "
             "asks: pred / exec | fails: pred / exec | within noise |",
             "|---|---|---|---|---|---|---|---|"]
    for c in cases:
        p, e, n = c["predicted"], c["executed"], c["runs"]
        ok = all(abs(e[x] - p[x]) <= _noise(p[x], n) for x in ("self", "ask", "fail"))
        two = "**" if sum(st["do"] == "act" for st in c["plan"] or ()) >= 2 else ""
        lines.append(f"| {c['kind']} | {c['initial']}→{c['final']} | {two}{c['now']}{two} | "
                     f"{c['expected_actions'] or 0:.2f} | {p['self']:.3f} / {e['self']:.3f} | "
                     f"{p['ask']:.3f} / {e['ask']:.3f} | {p['fail']:.3f} / {e['fail']:.3f} | "
                     f"{'yes' if ok else 'NO'} |")
    lines += ["", "Bold: goals that need two actions (the plan's likely course has two). "
              "Noise: 2 binomial standard errors over the runs.", "",
              "Each executed (state, action), by step of the episode:", "",
              *step_table(model, cases)]
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], allow_abbrev=False)
    ap.add_argument("--out", required=True, help="folder for the log, model and report")
    ap.add_argument("--kinds", nargs="+", default=["pear"])
    ap.add_argument("--trials", type=int, default=10)
    ap.add_argument("--runs", type=int, default=40, help="runs of a plan of several actions")
    ap.add_argument("--runs-single", type=int, default=10,
                    help="runs of a demonstration whose plan expects one action or fewer")
    ap.add_argument("--horizon", type=int, default=2)
    ap.add_argument("--motion", default="push")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=1)
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    factory = FourRegions(str(DOMAIN))
    spec = load_domain(DOMAIN)
    explore(factory, log=out / "explore.jsonl", domain=spec, kinds=args.kinds,
            trials=args.trials, seed=args.seed, workers=args.workers)
    model = learn(out / "explore.jsonl")
    model.save(out / "model.json")
    costs = Costs.from_mapping({**spec.costs, "horizon": args.horizon},
                               actions=model.domain.actions)
    robot = factory()
    planner = Planner(model)
    cases = []
    for kind in args.kinds:
        for initial, final in demonstrations(model.domain):
            t = time.perf_counter()
            goal = infer_goal(model, kind=kind, initial=initial, final=final,
                              horizon=costs.horizon)[1]
            line = () if goal is None else planner.plan(kind=kind, current=initial, goal=goal,
                                                        costs=costs).line
            several = sum(step["do"] == "act" for step in line) >= 2  # its likely course
            case = run_case(model, robot, spec, kind=kind, initial=initial, final=final,
                            motion=args.motion, costs=costs, seed=args.seed,
                            runs=args.runs if several else args.runs_single)
            case["seconds"] = round(time.perf_counter() - t, 1)
            cases.append(case)
            print(f"{kind} {initial}->{final}: plan {case['now']} "
                  f"(E[actions] {case['expected_actions'] or 0:.2f}); by itself predicted "
                  f"{case['predicted']['self']:.3f}, executed {case['executed']['self']:.3f} "
                  f"({case['seconds']} s)", flush=True)
    minutes = (time.perf_counter() - start) / 60
    write_atomic(out / "cases.json", json.dumps(cases, indent=1) + "\n")
    text = report(model, cases, minutes, args)
    write_atomic(out / "report.md", text)
    print(text)


if __name__ == "__main__":
    main()
