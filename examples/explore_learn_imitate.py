"""Self-discovery, learning and one imitation on the simulated tabletop, in a few lines.

    MUJOCO_GL=egl .venv/bin/python examples/explore_learn_imitate.py

Worker processes are started with 'spawn', which re-imports this script in each of them:
keep the work under ``if __name__ == "__main__":``.
"""

import likeme
from likeme.loops.explore import explore
from likeme.loops.imitate import imitate
from likeme.world import Tabletop


def main() -> None:
    # 1. The robot tries every action 5 times on the chicken from both table states.
    result = explore(log="chicken.jsonl", kinds=["chicken"], trials=5, seed=0, workers=2,
                     progress=True)
    print(f"{len(result.records)} trials, {result.n_disagreements} perception disagreements")

    # 2. Learn P(X_f | X_i, A) from what it saw.
    model = likeme.learn("chicken.jsonl")
    print("push_right from left:", model.transitions.proba("chicken", "left", "push_right"))

    # 3. The human lifts the chicken from left to right; the robot watches, infers the
    #    goal, and reaches it with its own best action (or asks for help).
    table = Tabletop()
    episode = imitate(model, table, kind="chicken", initial="left", final="right",
                      motion="place", tau=0.5, seed=1)
    d = episode.decision
    print(f"saw {episode.seen.initial} -> {episode.seen.final}; goal {d.goal}; "
          f"{'asked the human' if d.ask_human else d.action} (P = {d.p_success:.2f}); "
          f"result {episode.result}")
    table.close()


if __name__ == "__main__":
    main()
