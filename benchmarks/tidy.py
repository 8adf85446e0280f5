"""Tidy-up timings: the exact rule posterior (numpy enumeration) against pgmpy's variable
elimination on the same network, and a full tidy plan, same process (CPU time).

The issue's sizes: 50 rules x 10 objects for the posterior (target < 1 ms), a tidy plan for
10 objects (target < 10 ms). pgmpy is timed at a smaller size (it builds a network of
2 nodes per object) and both are printed with their ratio.

    .venv/bin/python benchmarks/tidy.py [--quick]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the tests' pgmpy oracle
from likeme.core import Domain, Model
from likeme.core.planning.costs import Costs
from likeme.core.tidying.rule_inference import outcome_given_target, rule_posterior
from likeme.core.tidying.rules import RuleSet
from likeme.core.tidying.scene import Scene
from likeme.core.tidying.tidy import TidyPlanner
from tests.core.core_pgmpy import rule_posterior_pgmpy  # noqa: E402


def random_case(n_rules: int, n_objects: int, *, n_states: int = 4, n_actions: int = 8,
                n_kinds: int = 5, seed: int = 0) -> tuple[Model, RuleSet, Scene]:
    rng = np.random.default_rng(seed)
    d = Domain(states=[f"s{j}" for j in range(n_states)],
               actions=[f"a{j}" for j in range(n_actions)],
               kinds=[f"k{j}" for j in range(n_kinds)])
    model = Model.from_counts(rng.integers(1, 10, size=d.shape), d)
    raw = {}
    for r in range(n_rules):
        kinds = [str(k) for k in rng.choice(d.kinds, size=rng.integers(1, n_kinds + 1),
                                            replace=False)]
        raw[f"r{r}"] = {"target": str(rng.choice(d.states)), "kinds": kinds}
    rules = RuleSet.from_dict(d, raw)
    objs = [{"name": f"o{j}", "kind": str(rng.choice(d.kinds)),
             "initial": str(rng.choice(d.states)), "final": str(rng.choice(d.states))}
            for j in range(n_objects)]
    return model, rules, Scene.from_objects(d, objs)


def best_of(fn, *, repeat: int, number: int) -> float:
    """Best mean CPU seconds per call over ``repeat`` windows of ``number`` calls (CPU
    time of this process: on a shared, loaded machine wall time mostly measures the
    others' work)."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.process_time()
        for _ in range(number):
            fn()
        best = min(best, (time.process_time() - t0) / number)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    args = parser.parse_args()
    repeat, number = (3, 20) if args.quick else (15, 200)
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")

    model, rules, scene = random_case(50, 10)
    outcome = outcome_given_target(model.transitions)
    t_post = best_of(lambda: rule_posterior(rules, scene, outcome=outcome),
                     repeat=repeat, number=number)
    print(f"rule posterior, 50 rules x 10 objects: {t_post * 1e6:8.1f} us  (target < 1000 us)")

    costs = Costs.from_tau(0.5, horizon=4)
    current = {o.name: (o.kind, o.final) for o in scene.objects}
    post = rule_posterior(rules, scene, outcome=outcome)
    tidy = TidyPlanner(model, costs=costs)
    tidy.plan(rules, post.rule, current)  # solves every (kind, target) once for these costs
    t_plan = best_of(lambda: tidy.plan(rules, post.rule, current), repeat=repeat, number=number)
    t_cold = best_of(lambda: TidyPlanner(model, costs=costs).plan(rules, post.rule, current),
                     repeat=repeat, number=max(1, number // 10))
    print(f"tidy plan, 10 objects, H = 4: {t_plan * 1e3:8.3f} ms with the policy solved, "
          f"{t_cold * 1e3:.3f} ms from the model  (target < 10 ms)")

    small = random_case(10, 4, seed=1)
    out_small = outcome_given_target(small[0].transitions)
    ours = rule_posterior(small[1], small[2], outcome=out_small)
    theirs = rule_posterior_pgmpy(*small)
    assert np.allclose(ours.probs, theirs, atol=1e-9), "likeme and pgmpy disagree"
    t_ours = best_of(lambda: rule_posterior(small[1], small[2], outcome=out_small),
                     repeat=repeat, number=number)
    t_pgmpy = best_of(lambda: rule_posterior_pgmpy(*small), repeat=max(2, repeat // 5), number=3)
    print(f"10 rules x 4 objects: likeme {t_ours * 1e6:.1f} us, pgmpy VariableElimination "
          f"(build + query) {t_pgmpy * 1e3:.1f} ms: {t_pgmpy / t_ours:.0f}x")


if __name__ == "__main__":
    main()
