"""Goal-based imitation from the paper's own robot data, in a few lines.

The Gambit robot explored: 10 trials of each action from each state, for three toy
objects. From those counts we learn what its actions do, watch a "demonstration" (a pear
moved from right to left), infer the goal, and decide: act, or ask the human.

    .venv/bin/python examples/decide_from_gambit.py
"""

import likeme

model = likeme.learn("gambit")  # the built-in dataset (likeme/data/gambit.md)
print(model)

# What the robot learned: pushing a pear from right to left works 4 times in 10.
print("P(final | pear, right, push_left):", model.transitions.proba("pear", "right", "push_left"))

# A human moved a pear from right to left. Which goal? Which of the robot's actions?
d = likeme.decide(model, kind="pear", initial="right", final="left", tau=0.5)
print(f"goal {d.goal} (P = {d.goal_posterior[d.goal]:.3f}); best action {d.action} "
      f"succeeds with P = {d.p_success:.2f} -> {d.reason}, ask the human: {d.ask_human}")

# The human placed a pear from left to right; the robot cannot grasp pears, so it pushes.
d = likeme.decide(model, kind="pear", initial="left", final="right")
print(f"left -> right: the robot does {d.action} (P = {d.p_success:.2f}, {d.reason})")

# The robot's own pear is off the table: nothing it can do reaches the goal.
d = likeme.decide(model, kind="pear", initial="left", final="right", current="off_table")
print(f"from off_table: action {d.action}, reason {d.reason}")

# Table I of the paper: trajectory vs goal-based vs interactive imitation.
for kind, by_motion in likeme.evaluate(model, tau=0.5).items():
    for motion, r in by_motion.items():
        print(f"{motion:5s} {kind:7s} " + "  ".join(f"{k} {v:.4f}" for k, v in r.items()))
