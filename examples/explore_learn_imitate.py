"""Self-discovery, learning and one imitation on the simulated tabletop, in a few lines.

    MUJOCO_GL=egl .venv/bin/python examples/explore_learn_imitate.py [--trials 5] [--workers 2]

Worker processes are started with 'spawn', which re-imports this script in each of them:
keep the work under ``if __name__ == "__main__":``.
"""

import argparse

import likeme
from likeme.loops.explore import ExecutorSettings, ExploreSettings, explore
from likeme.loops.imitate import Demonstration, imitate
from likeme.world import Tabletop


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, allow_abbrev=False,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--trials", type=int, default=5, help="trials per state and action")
    p.add_argument("--workers", type=int, default=2, help="simulators running in parallel")
    args = p.parse_args()

    # 1. The robot tries every action --trials times on the chicken from both table states.
    result = explore(settings=ExploreSettings(log="chicken.jsonl", kinds=["chicken"],
                                              trials=args.trials, seed=0, progress=True),
                     executor=ExecutorSettings(workers=args.workers))
    print(f"{len(result.records)} trials, {result.n_disagreements} perception disagreements")

    # 2. Learn P(X_f | X_i, A) from what it saw.
    model = likeme.learn("chicken.jsonl")
    print("push_right from left:", model.transitions.proba("chicken", "left", "push_right"))

    # 3. The human lifts the chicken from left to right; the robot watches, infers the
    #    goal, and reaches it with its own best action (or asks for help).
    table = Tabletop()
    shown = Demonstration(kind="chicken", initial="left", final="right", motion="place")
    episode = imitate(model, table, demonstration=shown, seed=1)   # tau 0.5, the paper's
    d = episode.decision
    print(f"saw {episode.seen.initial} -> {episode.seen.final}; goal {d.goal}; "
          f"{'asked the human' if d.ask_human else d.action} (P = {d.p_success:.2f}); "
          f"result {episode.result}")
    table.close()


if __name__ == "__main__":
    main()
