"""The Franka Emika Panda with its parallel-jaw hand, from gymnasium-robotics' kitchen
assets (``gymnasium_robotics/envs/assets/kitchen_franka/franka_assets``: MJCF and meshes
after Vikash Kumar's franka model, Apache-2.0; the package is MIT).

Read from the installed package at run time (the ``arms`` extra), then adapted to the
tabletop: gravity compensated like a torque-controlled Panda, critically damped joint
servos (the package's gains), the visual meshes in the arm's geom group, the links'
collision meshes off (only the fingers touch the world, as the Gambit arm's), and a
``grip`` site between the fingertips in the common convention
(``likeme.world.arms.arm_spec``). Joints, limits, actuators and masses are the package's.
"""

from __future__ import annotations

import mujoco
import numpy as np

from likeme.world import layout
from likeme.world.arms.adapt import adapt_bodies, add_grip_site, servo
from likeme.world.arms.arm_spec import Arm
from likeme.world.arms.packaged import package_file

__all__ = ["ARM"]

PACKAGE = "gymnasium_robotics"
FOLDER = "envs/assets/kitchen_franka/franka_assets"
JOINTS = tuple(f"robot:panda0_joint{i}" for i in range(1, 8))
FINGERS = ("r_gripper_finger_joint", "l_gripper_finger_joint")
FINGER_BODIES = ("panda0_leftfinger", "panda0_rightfinger")
KP = (870.0, 870.0, 870.0, 870.0, 120.0, 120.0, 120.0)  # [N m/rad] the package's gains
JOINT_DAMPING = 1.0   # [N m s/rad] passive; the servo damps critically
ARMATURE = 0.1        # [kg m^2] rotor inertia seen at each joint
FINGER_TRAVEL = 0.04  # [m] each finger's slide (the package's joint range)
#: [m] the grip site below the flange (link7's origin, along its z): the fingers' bodies
#: sit 0.1654 below it and their tips' lowest capsule reaches 0.0945 further.
TIP = 0.1654 + 0.0945
#: [rad] the fingers slide along link7's axis turned by -45 degrees (the package's quat).
FINGER_TURN = -np.pi / 4
#: [m] the base on the table frame: the Panda stands at the table's edge (shorter than the
#: Gambit arm, it reaches less of the table from the Gambit's pedestal).
BASE = (-0.62, 0.0)
#: [m] reach of a top-down grasp from the base axis (measured with the IK over the
#: table at the skills' heights; tests/world/test_arms.py checks it).
REACH = 0.80
HOME = (0.0, -1.7, 0.0, -2.5, 0.0, 0.5, -np.pi / 2)   # [rad] leaning back, hand high
READY = (0.0, 0.3, 0.0, -1.9, 0.0, 0.63, -np.pi / 2)  # [rad] hand down, grip frame = world
PUSH_FRONT = 0.02  # [m] the closed fingers' face ahead of the grip site
PUSH_SIDE = 0.03   # [m] the fingers' side, turned


def _spec() -> mujoco.MjSpec:
    folder = package_file(PACKAGE, f"{FOLDER}/chain.xml", arm="panda").parent
    xml = f"""<mujoco><include file="{folder / 'assets.xml'}"/>
<compiler meshdir="{folder / 'meshes'}"/>
<worldbody><body name="mount"><include file="{folder / 'chain.xml'}"/></body></worldbody>
<include file="{folder / 'actuator.xml'}"/></mujoco>"""
    spec = mujoco.MjSpec.from_string(xml)
    spec.nuser_actuator = -1   # the package's per-actuator user data: not used here
    for act in spec.actuators:
        act.userdata = []
    adapt_bodies(spec, touching=FINGER_BODIES, group=layout.GROUP_ARM, hide_collision=True)
    servo(spec, joints=JOINTS, kp=KP, damping=JOINT_DAMPING, armature=ARMATURE)
    c, s = np.cos(FINGER_TURN), np.sin(FINGER_TURN)
    # site x: the fingers' closing axis (link7's y turned); site z: back up link7's axis
    add_grip_site(spec.body("panda0_link7"), pos=(0.0, 0.0, TIP), x=(-s, c, 0.0),
                  z=(0.0, 0.0, -1.0))
    return spec


ARM = Arm(name="panda", joints=JOINTS, fingers=FINGERS, grip_site="grip", home=HOME,
          ready=READY, base=BASE, reach=REACH, max_opening=2 * FINGER_TRAVEL,
          finger_closed=(0.0, 0.0), finger_open=(FINGER_TRAVEL, FINGER_TRAVEL),
          push_front=PUSH_FRONT, push_side=PUSH_SIDE,
          source="gymnasium-robotics (kitchen_franka/franka_assets)",
          licence="MIT (gymnasium-robotics); the model: Apache-2.0 (vikashplus/franka)",
          prefix="panda/", spec=_spec)
