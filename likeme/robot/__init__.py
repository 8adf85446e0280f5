"""The robot: the protocol any robot, simulated or real, offers likeme (``Robot``,
``Demonstrator``, the optional ground-truth hook), the conformance checker that tells a
robot what it does wrong (``likeme.robot.check``), and a robot without physics for tests
and tutorials (``likeme.robot.scripted``).

The protocol's names are importable from here; the checker and the scripted robot are
public as ``likeme.testing.check_robot`` and ``likeme.testing.ScriptedRobot``. This
folder may import ``likeme.base``, ``likeme.core``, ``likeme.spec`` and
``likeme.perception`` (the frames and the camera a robot returns), numpy and OpenCV,
never the world, the loops or anything above them.
"""

from likeme.robot.protocol import (
    FAILURES,
    Demonstrator,
    Failure,
    GroundTruth,
    GroundTruthPosition,
    Outcome,
    ParameterisedRobot,
    Robot,
    check_model_domain,
    first_difference,
    true_position,
    true_state,
)

__all__ = ["Outcome", "Robot", "Demonstrator", "GroundTruth", "FAILURES", "Failure", "true_state",
           "check_model_domain", "first_difference", "ParameterisedRobot",
           "GroundTruthPosition", "true_position"]
