"""The paper's published numbers, to compare against (Table I of the paper)."""

from __future__ import annotations

__all__ = ["TABLE_I", "TABLE_I_NOTE"]

#: Table I: success rates of trajectory, goal-based and interactive goal-based imitation,
#: per object kind and demonstration type, as printed in the paper (tau = 0.5).
TABLE_I: dict[str, dict[str, dict[str, float]]] = {
    "pear": {"place": {"trajectory": 0.2250, "goal_based": 0.6750, "interactive": 0.8250},
             "push": {"trajectory": 0.6750, "goal_based": 0.6750, "interactive": 0.7250}},
    "lemon": {"place": {"trajectory": 0.5250, "goal_based": 0.6750, "interactive": 0.6750},
              "push": {"trajectory": 0.5750, "goal_based": 0.6750, "interactive": 0.6750}},
    "chicken": {"place": {"trajectory": 0.6500, "goal_based": 0.8000, "interactive": 0.8000},
                "push": {"trajectory": 0.7250, "goal_based": 0.8000, "interactive": 0.8000}},
}

TABLE_I_NOTE = (
    "The paper's rates are the model's predicted success probabilities, computed from the "
    "Gambit robot's 10 trials per (state, action); by that method the robot's published "
    "counts give every printed cell except pear / push / interactive, which comes out 0.825 "
    "where the paper prints 0.725 (the goal-based decisions do not depend on the "
    "demonstration's motion, so the place and push rows' interactive cells must be equal)."
)
