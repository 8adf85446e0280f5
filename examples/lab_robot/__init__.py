"""A lab's own robot, as a lab would bring it to likeme: a numpy arm with two skills, an
overhead RGB-D camera, a rectangular table of four quadrants and the floor (``lab.toml``),
a cup and a box, and a person who lifts or slides objects for it to watch. See
``docs/tutorials/own-robot.md``.

    likeme check-robot examples.lab_robot:make
"""

from examples.lab_robot.robot import DOMAIN_FILE, LabRobot, make, true_probabilities

__all__ = ["LabRobot", "make", "true_probabilities", "DOMAIN_FILE"]
