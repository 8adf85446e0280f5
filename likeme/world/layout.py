"""Where things are in the simulated world: the numbers every world module agrees on.

The MuJoCo world frame *is* the table frame: origin at the centre of the table top, z up,
the arm's base on the -x side. The table's outline, the states' regions and where objects
go in each come from the domain file (``likeme.spec``); ``TABLE_RADIUS`` is the paper's
table, the default of cameras built without a domain. All lengths [m].
"""

from __future__ import annotations

__all__ = [
    "TABLE_RADIUS", "TABLE_HEIGHT", "FLOOR_Z",
    "GROUP_STATIC", "GROUP_ARM", "GROUP_OBJECTS", "GROUP_HAND", "HAND_PARK",
    "CAMERA_NAME", "HAND_BODY", "OFF_TABLE_SHELF_Z", "ARM_BASE",
]

TABLE_RADIUS = 0.6          # [m] radius of the round table top (the work area)
TABLE_HEIGHT = 0.75         # [m] table top above the floor
FLOOR_Z = -TABLE_HEIGHT     # [m] the floor in the table frame

OFF_TABLE_SHELF_Z = -0.30  # [m] top of the shelf at the outside region's centre (objects
                           # pushed off the table land on the floor)
ARM_BASE = (-0.70, 0.0)    # [m] the arm's base yaw axis, just outside the table edge

# Geom groups (MuJoCo visual groups); the camera can hide groups when it renders.
GROUP_STATIC = 0    # floor, table, region line, off-table area
GROUP_ARM = 1       # the robot
GROUP_OBJECTS = 2   # pear, lemon, chicken
GROUP_HAND = 3      # the human's hand and forearm

CAMERA_NAME = "kinect"      # the RGB-D camera in the MJCF
HAND_BODY = "human_hand"    # the human's mocap body in the MJCF
HAND_PARK = (0.0, -3.0, 1.0)  # [m] where the hand waits, out of the camera's view
