"""A learning baseline on likeme/Tabletop-v0 against likeme's goal-based imitation, with
the same budget of robot trials as the paper's exploration (3 kinds x 2 starts x 6 actions
x 10 trials = 360 on the paper's domain).

- Baseline: a goal-conditioned epsilon-greedy bandit (tabular Q-learning with one-step
  episodes): a value per (kind, start, goal, action), learned from the reward of the
  budget's episodes spread evenly over the contexts.
- likeme: the same budget spent on goal-free self-discovery (every action from every
  start, equally often), learned as P(X_f | X_i, A) per kind; then, for each context, the
  action most likely to reach the goal (Algorithm 2's a_MAP, the goal given).

Both are then evaluated on the same seeded episodes (``--eval`` per context).

    .venv/bin/python examples/gym_baseline.py                 # the simulator, full size
    .venv/bin/python examples/gym_baseline.py --robot scripted     # ScriptedRobot (Gambit's counts)
    .venv/bin/python examples/gym_baseline.py --trials 2 --eval 2   # a quick look
"""

from __future__ import annotations

import argparse
import itertools
import time

import numpy as np

import likeme
from likeme.core import Experience
from likeme.envs import TabletopEnv

EPSILON = 0.2  # the bandit's exploration rate


def contexts(d: likeme.Domain) -> list[tuple[str, str, str]]:
    return list(itertools.product(d.kinds, d.start_states, d.goal_names))


def run(env: TabletopEnv, seed: int, ctx: tuple[str, str, str], action: int) -> tuple[float, dict]:
    kind, start, goal = ctx
    env.reset(seed=seed, options={"kind": kind, "start": start, "goal": goal})
    _, reward, _, _, info = env.step(action)
    return float(reward), info


def bandit(env: TabletopEnv, budget: int, rng: np.random.Generator) -> dict:
    """Greedy action per context after ``budget`` epsilon-greedy episodes."""
    ctxs, n_a = contexts(env.domain), len(env.domain.actions)
    q, n = np.zeros((len(ctxs), n_a)), np.zeros((len(ctxs), n_a))
    for t in range(budget):
        c = t % len(ctxs)
        a = int(rng.integers(n_a)) if rng.random() < EPSILON or not n[c].any() else \
            int(np.argmax(np.where(n[c] > 0, q[c], -1.0)))
        r, _ = run(env, 10_000 + t, ctxs[c], a)
        n[c, a] += 1
        q[c, a] += (r - q[c, a]) / n[c, a]
    return {ctx: int(np.argmax(np.where(n[i] > 0, q[i], -1.0))) for i, ctx in enumerate(ctxs)}


def goal_based(env: TabletopEnv, trials: int) -> tuple[dict, likeme.Model]:
    """a_MAP per context from ``trials`` exploration trials per (kind, start, action)."""
    d = env.domain
    exps = []
    for t, (kind, start, action) in enumerate(itertools.product(d.kinds, d.start_states,
                                                                d.actions)):
        for k in range(trials):
            _, info = run(env, 20_000 + t * trials + k, (kind, start, d.goal_names[0]),
                          d.actions.index(action))
            exps.append(Experience(kind, start, action, info["state"]))
    model = likeme.Model(likeme.TransitionModel(domain=d).fit(exps))
    plan = {}
    for kind, start, goal in contexts(d):
        a = int(model.goals.plan_action_[d.kinds.index(kind), d.states.index(start),
                                         d.goal_names.index(goal)])
        plan[kind, start, goal] = max(a, 0)  # unreachable: any action (none succeeds)
    return plan, model


def evaluate(env: TabletopEnv, policy: dict, episodes: int) -> float:
    wins = [run(env, 30_000 + j * 1000 + i, ctx, policy[ctx])[0] > 0.5
            for i, ctx in enumerate(policy) for j in range(episodes)]
    return float(np.mean(wins))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, allow_abbrev=False,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--trials", type=int, default=10,
                   help="exploration trials per (kind, start, action); the budget (default 10)")
    p.add_argument("--eval", type=int, default=10, help="evaluation episodes per context")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--robot", choices=("simulator", "scripted"), default="simulator",
                   help="the MuJoCo simulator, or likeme.testing.ScriptedRobot (moves objects "
                        "by the Gambit robot's own counts; MuJoCo-free, fast)")
    args = p.parse_args()
    if args.robot == "scripted":
        from likeme.testing import ScriptedRobot

        env = TabletopEnv(ScriptedRobot)
    else:
        env = TabletopEnv()
    d = env.domain
    budget = len(d.kinds) * len(d.start_states) * len(d.actions) * args.trials
    t0 = time.perf_counter()
    plan_b = bandit(env, budget, np.random.default_rng(args.seed))
    plan_g, _ = goal_based(env, args.trials)
    rate_b, rate_g = evaluate(env, plan_b, args.eval), evaluate(env, plan_g, args.eval)
    n = len(plan_b) * args.eval
    print(f"budget {budget} robot trials each; {len(plan_b)} contexts (kind, start, goal), "
          f"{n} evaluation episodes each")
    print(f"success: bandit (epsilon-greedy Q) {rate_b:.3f}   likeme goal-based {rate_g:.3f}")
    print(f"({time.perf_counter() - t0:.0f} s)")
    env.close()


if __name__ == "__main__":
    main()
