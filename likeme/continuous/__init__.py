"""Continuous positions and parameterised actions: a Gaussian-process self-model, goals
that are places, and acting or asking for them.

The layer above the exact core (which it does not change): a log whose trials record
positions and the parameters of the domain's parameterised actions (``[actions.NAME]
ranges``) is learned into a :class:`ContinuousModel` (:func:`learn_continuous`), saved
inside the model file beside the count model; :func:`infer_place` gives the posterior
over goal points of a demonstration and :func:`decide_place` the action, parameters and
predicted success for the robot's own object, through the project's one act-or-ask rule.
"""

from likeme.continuous.decide import Choice, PlaceDecision, choose, decide_place
from likeme.continuous.goals import GOAL_TOLERANCE, GoalPosterior, infer_place
from likeme.continuous.regions import region_table
from likeme.continuous.store import ContinuousModel, learn_continuous, load_continuous
from likeme.continuous.trials import ActionTrials, parameterised, read_trials

__all__ = ["ContinuousModel", "learn_continuous", "load_continuous", "infer_place",
           "GoalPosterior", "GOAL_TOLERANCE", "Choice", "PlaceDecision", "choose",
           "decide_place", "region_table", "ActionTrials", "parameterised", "read_trials"]
