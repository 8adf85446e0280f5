"""Tools for bringing your own robot: a conformance checker and a robot without physics.

- :func:`check_robot`: does a robot conform to ``likeme.robot.Robot``? Raises
  :class:`ConformanceError` naming the first problem; returns None otherwise.
- :class:`ScriptedRobot`: a robot (and Demonstrator) that moves objects by a transition
  table and renders its frames with the procedural ray-caster; ``ScriptedRobot()`` is
  ready on the paper's domain.

Both live in ``likeme.robot`` (``check`` and ``scripted``); this is their public import
path. It may import anything below the experiments.
"""

from likeme.robot.check import ConformanceError, check_robot
from likeme.robot.scripted import ScriptedRobot

__all__ = ["check_robot", "ConformanceError", "ScriptedRobot"]
