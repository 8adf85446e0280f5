"""Plans on the simulator: explore the four-region domain, learn, then imitate every
interesting demonstration closed-loop with the planner, and compare the executed outcome
of the goals that need two actions with what the plan predicted.

Per demonstration the human demonstrates once and the robot watches it; then ``--runs``
times, on a fresh seeded scene, the robot perceives its object, plans (``--horizon``
steps, tau from the costs), and executes step by step, re-planning from what it sees.
Predicted: the first plan's P(reaches the goal by itself), P(asks), P(fails), on the model
the robot learned. Executed: the fractions of runs ending so (by the simulator's ground
truth). Two noises: the runs' (binomial standard error) and the model's own (its
probabilities come from ``--trials`` trials per row: the standard deviation of the
prediction over ``MODEL_DRAWS`` parametric bootstrap models, each row's counts redrawn
multinomially from the learned row with its number of trials). "Within noise":
|executed - predicted| <= 2 sqrt(SE_runs^2 + SE_model^2); the report also shows the
verdict on the runs' noise alone.

The four-region domain lays each object with the robot's own pushes (``[scene]
lay_with``), so exploration and every step of a plan start where its pushes leave
objects (see likeme.world.tabletop).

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

import numpy as np

from likeme.base.files import write_atomic
from likeme.base.seeds import trial_seed
from likeme.core import Costs, Model, Planner, demonstrations, learn, load_model
from likeme.core.decisions.pursuit import infer_goal
from likeme.loops.explore import ExecutorSettings, ExploreSettings, explore
from likeme.loops.imitate import Demonstration, ImitateSettings, imitate
from likeme.loops.seen import watch_demonstration
from likeme.spec import load_domain
from likeme.world import Tabletop

DOMAIN = Path(__file__).resolve().parents[1] / "examples" / "domains" / "four-regions.toml"
MODEL_DRAWS = 400  # bootstrap models for the prediction's own standard error
OUTCOMES = ("self", "ask", "fail")


class FourRegions:
    """A picklable factory of simulated robots on the domain file."""

    def __init__(self, path: str) -> None:
        self.path = path

    def __call__(self) -> Tabletop:
        return Tabletop(domain=self.path)


def _se_runs(p: float, n: int) -> float:
    """Binomial standard error of a fraction of ``n`` runs with probability ``p`` (p(1-p)
    floored at 1/n, so a prediction of 0 or 1 still allows a surprise)."""
    return math.sqrt(max(p * (1.0 - p), 1.0 / n) / n)


def model_se(model, cases: list[dict], costs: Costs, *, seed: int) -> None:
    """Add ``model_se`` (outcome -> standard deviation of the first plan's prediction over
    MODEL_DRAWS bootstrap models) to every case, in place."""
    rng = np.random.default_rng(seed)
    counts = model.counts
    n = counts.sum(axis=-1, keepdims=True)
    p = np.divide(counts, n, out=np.zeros(counts.shape), where=n > 0)
    draws: list[list[tuple[float, float, float]]] = [[] for _ in cases]
    for _ in range(MODEL_DRAWS):
        redrawn = rng.multinomial(n[..., 0], p)
        planner = Planner(Model.from_counts(redrawn, model.domain, model.prior))
        for c, out in zip(cases, draws, strict=True):
            if c["goal"] is None:
                out.append((0.0, 0.0, 0.0))
                continue
            pl = planner.plan(kind=c["kind"], current=c["initial"], goal=c["goal"], costs=costs)
            out.append((pl.p_self, pl.p_ask, pl.p_fail))
    for c, out in zip(cases, draws, strict=True):
        c["model_se"] = dict(zip(OUTCOMES, np.std(np.array(out), axis=0).tolist(),
                                 strict=True))


def within(case: dict, *, model: bool) -> bool:
    """Executed within 2 standard errors of predicted, for every outcome."""
    p, e, n = case["predicted"], case["executed"], case["runs"]
    se_m = case.get("model_se", {}) if model else {}
    return all(abs(e[x] - p[x]) <= 2.0 * math.hypot(_se_runs(p[x], n), se_m.get(x, 0.0))
               for x in OUTCOMES)


def run_case(model, robot, spec, *, kind, initial, final, motion, costs, runs, seed):
    seen = watch_demonstration(robot, kind=kind, initial=initial, final=final, motion=motion,
                               seed=trial_seed(seed, "demonstrate", kind, initial, final,
                                               motion))
    shown = Demonstration(kind=kind, seen=seen, robot_from=initial)
    episodes = [imitate(model, robot, demonstration=shown, settings=ImitateSettings(costs=costs),
                        seed=seed, run=m) for m in range(runs)]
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
             "| kind | demo | runs | plan now | E[actions] | by itself: predicted ± model SE / "
             "executed ± runs SE | asks: pred / exec | fails: pred / exec | within noise "
             "(runs + model) | (runs alone) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for c in cases:
        p, e, n = c["predicted"], c["executed"], c["runs"]
        sm = c.get("model_se", {}).get("self", 0.0)
        two = "**" if sum(st["do"] == "act" for st in c["plan"] or ()) >= 2 else ""
        lines.append(f"| {c['kind']} | {c['initial']}→{c['final']} | {n} | {two}{c['now']}{two} | "
                     f"{c['expected_actions'] or 0:.2f} | {p['self']:.3f} ± {sm:.3f} / "
                     f"{e['self']:.3f} ± {_se_runs(p['self'], n):.3f} | "
                     f"{p['ask']:.3f} / {e['ask']:.3f} | {p['fail']:.3f} / {e['fail']:.3f} | "
                     f"{'yes' if within(c, model=True) else 'NO'} | "
                     f"{'yes' if within(c, model=False) else 'NO'} |")
    lines += ["", "Bold: goals that need two actions (the plan's likely course has two). "
              "Within noise: |executed - predicted| <= 2 sqrt(SE_runs^2 + SE_model^2) for "
              "by itself, asks and fails; SE_model from "
              f"{MODEL_DRAWS} bootstrap models of the exploration's counts.", "",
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
    ap.add_argument("--report-only", action="store_true",
                    help="rewrite the report from the folder's model.json and cases.json")
    args = ap.parse_args()
    out = Path(args.out)
    if args.report_only:
        model, cases = load_model(out / "model.json"), json.loads((out / "cases.json").read_text())
        spec = load_domain(DOMAIN)
        costs = Costs.from_mapping({**spec.costs, "horizon": args.horizon},
                                   actions=model.domain.actions)
        model_se(model, cases, costs, seed=args.seed)
        write_atomic(out / "cases.json", json.dumps(cases, indent=1) + "\n")
        write_atomic(out / "report.md", report(model, cases, 0.0, args))
        print(report(model, cases, 0.0, args))
        return
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    factory = FourRegions(str(DOMAIN))
    spec = load_domain(DOMAIN)
    explore(factory, settings=ExploreSettings(log=out / "explore.jsonl", kinds=args.kinds,
                                              trials=args.trials, seed=args.seed),
            domain=spec, executor=ExecutorSettings(workers=args.workers))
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
    model_se(model, cases, costs, seed=args.seed)
    minutes = (time.perf_counter() - start) / 60
    write_atomic(out / "cases.json", json.dumps(cases, indent=1) + "\n")
    text = report(model, cases, minutes, args)
    write_atomic(out / "report.md", text)
    print(text)


if __name__ == "__main__":
    main()
