"""The probabilistic core of likeme: pure numpy, exact, domain-agnostic.

Learn ``P(X_f | X_i, A)`` per object kind from the robot's own trials, infer the goal of a
demonstration, choose the action most likely to reach it, and act or ask the human
(the paper's section II, Algorithms 1 and 2).
"""

from likeme.base.errors import (
    CameraError,
    DataError,
    DomainError,
    FrameError,
    LikemeError,
    ModelFileError,
    UnknownNameError,
    WorldError,
)
from likeme.core.decisions.act_or_ask import REASONS, act_or_ask, asks
from likeme.core.decisions.batch import BatchDecision
from likeme.core.decisions.decide import Decision, decide
from likeme.core.decisions.evaluate import APPROACHES, check_mimic, demonstrations, evaluate
from likeme.core.decisions.inference import check_tau
from likeme.core.decisions.pursuit import pursuit_likelihood
from likeme.core.domain import Domain
from likeme.core.learning.datasets import DATASETS, dataset_info, dataset_text
from likeme.core.learning.experience import (
    Experience,
    count_experiences,
    read_counts,
    read_experiences,
)
from likeme.core.learning.goals import GoalModel
from likeme.core.learning.model import Model, learn, load_model
from likeme.core.learning.transitions import TransitionModel, check_prior
from likeme.core.planning.costs import Costs
from likeme.core.planning.plan import PLAN_REASONS, Plan, Planner, Step, plan
from likeme.core.uncertainty.posterior import check_confidence

__all__ = [
    "APPROACHES",
    "BatchDecision",
    "CameraError",
    "Costs",
    "DATASETS",
    "DataError",
    "Decision",
    "Domain",
    "DomainError",
    "Experience",
    "FrameError",
    "GoalModel",
    "LikemeError",
    "Model",
    "ModelFileError",
    "PLAN_REASONS",
    "Plan",
    "Planner",
    "REASONS",
    "Step",
    "TransitionModel",
    "UnknownNameError",
    "WorldError",
    "check_confidence",
    "act_or_ask",
    "asks",
    "check_mimic",
    "check_prior",
    "check_tau",
    "count_experiences",
    "dataset_info",
    "dataset_text",
    "decide",
    "demonstrations",
    "evaluate",
    "learn",
    "load_model",
    "plan",
    "pursuit_likelihood",
    "read_counts",
    "read_experiences",
]
