"""likeme: goal-based imitation learning for robots, bootstrapped by self-discovery.

The robot tries its own actions and learns what they do to objects
(``learn``), infers the goal of a human demonstration and decides how to reach
it with its own body, or asks for help (``decide``), and scores the approaches
of the paper's Table I (``evaluate``).
"""

from likeme.core import (
    Decision,
    Domain,
    GoalModel,
    LikemeError,
    Model,
    TransitionModel,
    decide,
    evaluate,
    learn,
    load_model,
)

__version__ = "0.1.0"

__all__ = [
    "Decision",
    "Domain",
    "GoalModel",
    "LikemeError",
    "Model",
    "TransitionModel",
    "decide",
    "evaluate",
    "learn",
    "load_model",
    "__version__",
]
