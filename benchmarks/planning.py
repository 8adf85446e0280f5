"""Planner timings: likeme's sparse finite-horizon DP vs the MDP Toolbox's FiniteHorizon
(hiive mdptoolbox) on the same problem, and one act-or-ask decision at the paper's size vs
pgmpy's junction tree (BeliefPropagation), same process, same answers checked first.

- a full plan (the whole policy: every state x every step) for one kind and one goal at
  100 states x 60 actions x H = 10, learned from 10 trials per (state, action), prior 0;
- one decision at the paper's size: goal inference + the H = 1 plan (= Algorithm 2).

    .venv/bin/python benchmarks/planning.py [--quick]
"""

from __future__ import annotations

import argparse
import os
import time
import warnings

import numpy as np
from inference import PgmpyDecider, fmt, per_call, pgmpy_network

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    import hiive.mdptoolbox.mdp as mdp
    from pgmpy.inference import BeliefPropagation

import likeme
from likeme.core import Domain, Model, demonstrations
from likeme.core.planning.costs import Costs
from likeme.core.planning.plan import Planner

TRIALS = 10  # per (state, action), as the paper's exploration
CPU_WINDOW = 0.02  # [s] of CPU time per timed window: process_time ticks are ~1 us


def cpu_per_call(fn, *, repeat: int) -> tuple[float, float]:
    """(min, median) CPU time of one call [s] (``time.process_time``) over ``repeat``
    windows of calls: CPU time, not wall, so other processes on a shared machine count
    only through the caches they share."""
    n = 1
    while True:
        t = time.process_time()
        for _ in range(n):
            fn()
        if time.process_time() - t >= CPU_WINDOW or n >= 1 << 16:
            break
        n *= 2
    times = []
    for _ in range(repeat):
        t = time.process_time()
        for _ in range(n):
            fn()
        times.append((time.process_time() - t) / n)
    return min(times), float(np.median(times))


def toolbox_problem(probs: np.ndarray, target: int, alive: np.ndarray, costs: Costs,
                    act: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The same act-or-ask problem as a plain MDP: one absorbing END state, asking as the
    last action; entering the target (+R) or a dead state (-fail) ends the episode."""
    n_s, n_a, _ = probs.shape
    end, ask = n_s, n_a
    p = np.zeros((n_a + 1, n_s + 1, n_s + 1))
    r = np.zeros((n_s + 1, n_a + 1))
    keep = alive.copy()
    keep[target] = False
    for a in range(n_a):
        p[a, :n_s, :n_s] = probs[:, a] * keep
        p[a, :n_s, end] = np.maximum(1.0 - p[a, :n_s, :n_s].sum(axis=1), 0.0)
        lost = 1.0 - probs[:, a].sum(axis=1) + (probs[:, a] * ~alive).sum(axis=1)
        r[:n_s, a] = -act[a] + costs.reward * probs[:, a, target] - costs.fail * lost
    p[ask, :, end] = 1.0
    r[:n_s, ask] = costs.reward - costs.ask
    p[:, end, :] = 0.0
    p[:, end, end] = 1.0
    p[:, target, :] = 0.0
    p[:, target, end] = 1.0
    r[target, :] = costs.reward
    r[end, :] = 0.0
    terminal = np.full(n_s + 1, -costs.fail)
    terminal[end] = 0.0
    return p, r, terminal


def large(repeat: int, *, n_states: int = 100, n_actions: int = 60, horizon: int = 10) -> None:
    rng = np.random.default_rng(0)
    dom = Domain(states=[f"s{i}" for i in range(n_states)],
                 actions=[f"a{i}" for i in range(n_actions)], kinds=["k0"])
    counts = rng.multinomial(TRIALS, rng.dirichlet(np.full(n_states, 0.05)),
                             size=(1, n_states, n_actions))
    model = Model.from_counts(counts, dom)
    costs = Costs(reward=1.0, ask=0.4, fail=1.0, act_default=0.02, horizon=horizon)
    planner = Planner(model)
    g = 7
    t_full = per_call(lambda: planner.tables(costs, kind=0, goal=g), repeat=repeat)
    cpu_min, cpu_med = cpu_per_call(lambda: planner.tables(costs, kind=0, goal=g),
                                    repeat=10 * repeat)
    t_plan = per_call(lambda: planner.plan(kind="k0", current="s3", goal="s7", costs=costs),
                      repeat=repeat)
    t_build = per_call(lambda: Planner(model), repeat=max(2, repeat // 3))
    t_all = per_call(lambda: planner.tables(costs), repeat=max(2, repeat // 3))
    act = np.asarray(costs.action_costs(dom.actions))
    p, r, terminal = toolbox_problem(model.transitions.probs_[0], g, planner.alive_[0, :, g],
                                     costs, act)

    def toolbox():
        fh = mdp.FiniteHorizon(p, r, 1.0, horizon, h=terminal)
        fh.run()
        return fh

    fh = toolbox()
    ours = planner.tables(costs, kind=0, goal=g)
    scale = costs.reward + costs.fail
    np.testing.assert_allclose(ours.value[-1, 0, :, 0] * scale - costs.fail, fh.V[:n_states, 0],
                               atol=1e-9)  # same problem, same answer
    t_tool = per_call(toolbox, repeat=max(2, repeat // 3))
    nnz = int((planner.kernels_[0].data > 0).sum())
    print(f"\n{n_states} states x {n_actions} actions x H = {horizon}, one kind, {TRIALS} "
          f"trials per (state, action): {nnz} nonzero transitions "
          f"({nnz / (n_states * n_actions):.1f} per row)")
    print(f"  full plan, one goal (policy for every state x step): {fmt(t_full)} wall; "
          f"CPU {fmt(cpu_min).strip()} min, {fmt(cpu_med).strip()} median of {10 * repeat} "
          f"(target < 1 ms)")
    print(f"  Planner.plan (that + the result object):             {fmt(t_plan)}")
    print(f"  MDP Toolbox FiniteHorizon, same problem:             {fmt(t_tool)}  "
          f"(likeme {t_tool / t_full:.0f}x faster; values equal)")
    print(f"  Planner(model) once per model (kernel, reachability): {fmt(t_build)}")
    print(f"  every goal of the kind at once ({n_states} goals):      {fmt(t_all)}")


def paper_size(repeat: int) -> None:
    model = likeme.learn("gambit")
    d = model.domain
    demos = demonstrations(d)
    engine = PgmpyDecider(BeliefPropagation(pgmpy_network(model, 0)))
    targets = model.goals.targets_
    costs = Costs()  # tau = 0.5, H = 1
    planner = Planner(model)

    def ours():  # Algorithm 2 with the planner as its act-or-ask policy
        for i, f in demos:
            x = likeme.decide(model, kind="pear", initial=i, final=f)  # goal inference
            planner.choose(0, d.states.index(i), d.goal_names.index(x.goal), costs)

    for i, f in demos:  # same answers first
        x = likeme.decide(model, kind="pear", initial=i, final=f)
        pl = planner.plan(kind="pear", current=i, goal=x.goal, costs=costs)
        g, a, p = engine.decide(d.states.index(i), d.states.index(f), targets)
        assert (d.goal_names[g], d.actions[a]) == (x.goal, pl.action)
        assert abs(p - pl.p_act) < 1e-9
    def bp():
        return [engine.decide(d.states.index(i), d.states.index(f), targets) for i, f in demos]

    t_ours = per_call(ours, repeat=repeat) / len(demos)
    t_bp = per_call(bp, repeat=max(2, repeat // 2)) / len(demos)
    c_ours = cpu_per_call(ours, repeat=10 * repeat)[0] / len(demos)
    c_bp = cpu_per_call(bp, repeat=repeat)[0] / len(demos)
    print("Paper's network (3 states, 6 actions, 3 goals), pear, one decision "
          "(goal inference + the H = 1 plan, solved once per model and costs)")
    t_plan = per_call(lambda: planner.plan(kind="pear", current="right", goal="left",
                                           costs=costs), repeat=repeat)
    print(f"  likeme goal inference + Planner.choose: {fmt(t_ours)} wall; "
          f"CPU {fmt(c_ours).strip()} min")
    print(f"  pgmpy BeliefPropagation (3 queries):   {fmt(t_bp)} wall; "
          f"CPU {fmt(c_bp).strip()} min  (likeme {t_bp / t_ours:.0f}x faster wall, "
          f"{c_bp / c_ours:.0f}x CPU; target >= 500x)")
    print(f"  (the full Plan result, policy and words: {fmt(t_plan)})")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], allow_abbrev=False)
    ap.add_argument("--quick", action="store_true", help="fewer repeats")
    args = ap.parse_args()
    repeat = 3 if args.quick else 9
    print(f"numpy {np.__version__}, {os.cpu_count()} CPUs (shared; best of {repeat})\n")
    paper_size(repeat)
    large(repeat)


if __name__ == "__main__":
    main()
