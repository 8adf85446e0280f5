"""Where things are in the simulated world: the numbers every world module agrees on.

The MuJoCo world frame *is* the table frame of DESIGN.md: origin at the centre of the
table top, z up, the line between the regions is the x axis, ``left`` is y > 0,
``right`` is y < 0, and beyond ``TABLE_RADIUS`` is ``off_table``. All lengths [m].
"""

from __future__ import annotations

__all__ = [
    "TABLE_RADIUS", "TABLE_HEIGHT", "FLOOR_Z", "REGION_CENTRES", "OFF_TABLE_CENTRE",
    "GROUP_STATIC", "GROUP_ARM", "GROUP_OBJECTS", "GROUP_HAND", "HAND_PARK",
    "CAMERA_NAME", "HAND_BODY", "OFF_TABLE_SHELF_Z", "ARM_BASE",
]

TABLE_RADIUS = 0.6          # [m] radius of the round table top (the work area)
TABLE_HEIGHT = 0.75         # [m] table top above the floor
FLOOR_Z = -TABLE_HEIGHT     # [m] the floor in the table frame

# Where a place action, the human, or reset() aims for in each state: (x, y) [m].
REGION_CENTRES = {"left": (0.05, 0.28), "right": (0.05, -0.28)}
OFF_TABLE_CENTRE = (-0.25, 0.82)  # [m] the off-table landing area: a low shelf left of the arm
OFF_TABLE_SHELF_Z = -0.30  # [m] top of the off-table shelf (objects pushed off land on the floor)
ARM_BASE = (-0.70, 0.0)    # [m] the arm's base yaw axis, just outside the table edge

# Geom groups (MuJoCo visual groups); the camera can hide groups when it renders.
GROUP_STATIC = 0    # floor, table, region line, off-table area
GROUP_ARM = 1       # the robot
GROUP_OBJECTS = 2   # pear, lemon, chicken
GROUP_HAND = 3      # the human's hand and forearm

CAMERA_NAME = "kinect"      # the RGB-D camera in the MJCF
HAND_BODY = "human_hand"    # the human's mocap body in the MJCF
HAND_PARK = (0.0, -3.0, 1.0)  # [m] where the hand waits, out of the camera's view
