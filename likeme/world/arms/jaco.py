"""The Kinova Jaco arm with its three-finger hand, from dm_control's ``third_party/kinova``
(``jaco_arm.xml``, ``jaco_hand.xml`` and their meshes; dm_control is Apache-2.0, the
Kinova models are shipped there under Kinova's BSD-3-Clause licence).

Read from the installed package at run time (the ``arms`` extra), the hand attached at
the arm's ``wristsite`` as dm_control attaches it, then adapted to the tabletop: gravity
compensated, position servos on the six joints and the three fingers (the package
declares none; dm_control drives the arm in code), the links' contacts off (only the
hand's fingers touch the world), the meshes in the arm's geom group, and a ``grip`` site
between the fingertips in the common convention (``likeme.world.arms.arm_spec``).
"""

from __future__ import annotations

import mujoco

from likeme.world import layout
from likeme.world.arms.adapt import adapt_bodies, add_grip_site, servo
from likeme.world.arms.arm_spec import Arm
from likeme.world.arms.packaged import package_file

__all__ = ["ARM"]

PACKAGE = "dm_control"
FOLDER = "third_party/kinova"
JOINTS = tuple(f"joint_{i}" for i in range(1, 7))
FINGER_JOINTS = ("hand/finger_1", "hand/finger_2", "hand/finger_3")
FINGER_BODIES = ("hand/b_finger_1", "hand/b_finger_tip_1", "hand/b_finger_2",
                 "hand/b_finger_tip_2", "hand/b_finger_3", "hand/b_finger_tip_3")
KP = (800.0, 1200.0, 800.0, 150.0, 150.0, 150.0)  # [N m/rad] joint servos, base first
FINGER_KP = 20.0       # [N m/rad] finger servos ...
FINGER_ARMATURE = 0.1  # [kg m^2] ... on the package's finger armature
JOINT_DAMPING = 0.5    # [N m s/rad] passive; the servo damps critically
ARMATURE = 0.05        # [kg m^2] rotor inertia seen at each joint
FINGER_OPEN = 0.15     # [rad] the fingers' joint range (the package's): open ...
FINGER_CLOSED = 1.35   # [rad] ... and closed
#: [m] the fingertips' spread, fully open (measured on the compiled hand)
MAX_OPENING = 0.16
TIP = -0.19            # [m] the grip site on the hand's axis, between the fingertips
BASE = (-0.52, 0.0)    # [m] the base on the table frame: clamped on the table, 8 cm from its edge
REACH = 0.68           # [m] top-down reach from the base axis (tests/world/test_arms.py)
HOME = (-2.84, 3.7, 4.85, 1.1, -2.65, -0.17)  # [rad] turned back, hand behind its base
READY = (0.0, 2.57, 4.77, 0.3, -1.11, 2.01)   # [rad] hand down, grip frame = world
#: [rad] home with the shoulder upright: the arm above its base, hiding no more of the
#: table than its base does (1314 of the table's 141018 pixels at 640x480; home: 4386)
OBSERVE = (-2.84, 3.1, 4.85, 1.1, -2.65, -0.17)
PUSH_FRONT = 0.03      # [m] the closed fingers' face ahead of the grip site
PUSH_SIDE = 0.035      # [m] the fingers' side, turned


def _spec() -> mujoco.MjSpec:
    arm = mujoco.MjSpec.from_file(str(package_file(PACKAGE, f"{FOLDER}/jaco_arm.xml",
                                                   arm="jaco")))
    hand = mujoco.MjSpec.from_file(str(package_file(PACKAGE, f"{FOLDER}/jaco_hand.xml",
                                                    arm="jaco")))
    arm.site("wristsite").attach_body(hand.body("hand"), "hand/", "")
    adapt_bodies(arm, touching=FINGER_BODIES, group=layout.GROUP_ARM, hide_collision=False)
    servo(arm, joints=JOINTS, kp=KP, damping=JOINT_DAMPING, armature=ARMATURE)
    servo(arm, joints=FINGER_JOINTS, kp=(FINGER_KP,) * 3, damping=JOINT_DAMPING,
          armature=FINGER_ARMATURE)
    # site x: the hand's closing axis (finger 1 faces fingers 2 and 3 along the hand's y)
    add_grip_site(arm.body("hand/hand"), pos=(0.0, 0.0, TIP), x=(0.0, 1.0, 0.0),
                  z=(0.0, 0.0, 1.0))
    return arm


ARM = Arm(name="jaco", joints=JOINTS, fingers=FINGER_JOINTS, grip_site="grip", home=HOME,
          ready=READY, base=BASE, reach=REACH, max_opening=MAX_OPENING,
          finger_closed=(FINGER_CLOSED,) * 3, finger_open=(FINGER_OPEN,) * 3,
          push_front=PUSH_FRONT, push_side=PUSH_SIDE, base_sign=-1.0, observe=OBSERVE,
          source="dm_control (third_party/kinova)",
          licence="Apache-2.0 (dm_control); the Kinova models: BSD-3-Clause (Kinova)",
          prefix="jaco/", spec=_spec)
