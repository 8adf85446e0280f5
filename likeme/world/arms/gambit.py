"""The Gambit-like arm written for likeme (the default arm), in MJCF.

Joints (Gambit, paper III): base yaw, shoulder pitch, elbow pitch, forearm roll, wrist
pitch, wrist roll, and a parallel-jaw gripper (two slides). Position actuators, gravity
compensation on every link. With every joint at zero the arm stretches along +x and
the hand points straight down, so the ``grip`` site (between the fingertips) has the
world's orientation: a top-down grasp with yaw ``psi`` is the rotation ``Rz(psi)``, and
the gripper closes along the site's x axis.
"""

from __future__ import annotations

import numpy as np

from likeme.world import layout
from likeme.world.arms.arm_spec import Arm

__all__ = ["ARM", "JOINTS", "FINGERS", "HOME", "READY", "GRIP_SITE", "arm_mjcf",
           "arm_actuators_mjcf", "MAX_OPENING", "KNUCKLE"]

JOINTS = ("base_yaw", "shoulder", "elbow", "forearm_roll", "wrist_pitch", "wrist_roll")
FINGERS = ("finger_l", "finger_r")
GRIP_SITE = "grip"
MAX_OPENING = 0.09   # [m] distance between the finger pads, fully open
SHOULDER_HEIGHT = 0.40  # [m] above the table top
UPPER_ARM = 0.65     # [m] shoulder to elbow
FOREARM = 0.65       # [m] elbow to wrist
HAND = 0.155         # [m] wrist pitch axis to fingertips
#: [m] radius of the rounded knuckle along each finger's outer face: the part that pushes.
KNUCKLE = 0.012

#: Home: folded up behind the table edge, the same after every action [rad].
HOME = np.array([0.0, -1.45, 2.6, 0.0, 0.4, 0.0])
#: The seed posture for inverse kinematics: elbow up, hand down [rad].
READY = np.array([0.0, -0.6, 1.5, 0.0, -0.9, 0.0])

_RANGES = {"base_yaw": (-2.6, 2.6), "shoulder": (-1.9, 1.3), "elbow": (-0.3, 2.9),
           "forearm_roll": (-2.8, 2.8), "wrist_pitch": (-2.4, 2.4), "wrist_roll": (-3.1, 3.1)}
_KP = {"base_yaw": 1500, "shoulder": 2500, "elbow": 2000, "forearm_roll": 300,
       "wrist_pitch": 400, "wrist_roll": 200}
#: Actuator torque limits [N m]: gravity is compensated, so these only move the arm and
#: bound how hard it can press on the table or an object.
_TORQUE = {"base_yaw": 120, "shoulder": 150, "elbow": 100, "forearm_roll": 20,
           "wrist_pitch": 25, "wrist_roll": 15}
_GREY = 'rgba="0.55 0.56 0.58 1"'
_DARK = 'rgba="0.3 0.31 0.33 1"'


def _link(group: int, mass: float) -> str:
    return f'group="{group}" contype="0" conaffinity="0" mass="{mass}" {_GREY}'


def _finger(side: str, sign: int, material: str) -> str:
    """One jaw of the gripper: a pad and an outer knuckle on a slide that opens along
    ``sign`` * x (``sign`` = 1 for the left finger, -1 for the right)."""
    return f"""<body name="finger_{side}" pos="0 0 -0.035" gravcomp="1">
  <joint name="finger_{side}" type="slide" axis="{sign} 0 0" range="0 {MAX_OPENING / 2}"
         armature="0.01" damping="1"/>
  <geom name="pad_{side}" type="box" size="0.005 0.03 0.035" pos="{0.005 * sign} 0 -0.035"
        {material}/>
  <geom name="knuckle_{side}" type="capsule" size="{KNUCKLE}"
        fromto="{0.01 * sign} 0 -0.01 {0.01 * sign} 0 {-0.07 + KNUCKLE}" {material}/>
</body>"""


def arm_mjcf(base: tuple[float, float] = layout.ARM_BASE) -> str:
    """The arm as a ``<body>`` tree for ``<worldbody>``, base at ``base`` (x, y) [m]."""
    g = layout.GROUP_ARM
    bx, by = base
    r = _RANGES
    fing = (f'group="{g}" condim="4" friction="0.1 0.005 0.0001" {_DARK} '
            'solref="0.01 1" mass="0.05"')
    return f"""
<body name="arm_turret" pos="{bx} {by} 0" gravcomp="1">
  <joint name="base_yaw" axis="0 0 1" range="{r['base_yaw'][0]} {r['base_yaw'][1]}"
         armature="0.05" damping="2"/>
  <geom type="cylinder" size="0.07 {SHOULDER_HEIGHT / 2}" pos="0 0 {SHOULDER_HEIGHT / 2}"
        {_link(g, 4)}/>
  <body name="upper_arm" pos="0 0 {SHOULDER_HEIGHT}" gravcomp="1">
    <joint name="shoulder" axis="0 1 0" range="{r['shoulder'][0]} {r['shoulder'][1]}"
           armature="0.05" damping="2"/>
    <geom type="capsule" fromto="0 0 0 {UPPER_ARM} 0 0" size="0.035" {_link(g, 1.5)}/>
    <body name="forearm" pos="{UPPER_ARM} 0 0" gravcomp="1">
      <joint name="elbow" axis="0 1 0" range="{r['elbow'][0]} {r['elbow'][1]}"
             armature="0.05" damping="2"/>
      <geom type="capsule" fromto="0 0 0 0.12 0 0" size="0.03" {_link(g, 0.5)}/>
      <body name="forearm_link" pos="0.12 0 0" gravcomp="1">
        <joint name="forearm_roll" axis="1 0 0"
               range="{r['forearm_roll'][0]} {r['forearm_roll'][1]}" armature="0.01" damping="0.5"/>
        <geom type="capsule" fromto="0 0 0 {FOREARM - 0.12} 0 0" size="0.027" {_link(g, 0.8)}/>
        <body name="wrist" pos="{FOREARM - 0.12} 0 0" gravcomp="1">
          <joint name="wrist_pitch" axis="0 1 0"
                 range="{r['wrist_pitch'][0]} {r['wrist_pitch'][1]}" armature="0.01" damping="0.5"/>
          <geom type="sphere" size="0.03" {_link(g, 0.3)}/>
          <body name="hand" pos="0 0 -0.05" gravcomp="1">
            <joint name="wrist_roll" axis="0 0 1"
                   range="{r['wrist_roll'][0]} {r['wrist_roll'][1]}" armature="0.01" damping="0.3"/>
            <geom type="box" size="0.06 0.025 0.015" pos="0 0 -0.02" {_link(g, 0.3)}/>
            <site name="{GRIP_SITE}" pos="0 0 -0.105" size="0.005" group="5"/>
            {_finger("l", 1, fing)}
            {_finger("r", -1, fing)}
          </body>
        </body>
      </body>
    </body>
  </body>
</body>"""


def arm_actuators_mjcf() -> str:
    """Position actuators (one per joint, one per finger) for ``<actuator>``."""
    rows = [f'<position name="{j}" joint="{j}" kp="{_KP[j]}" dampratio="1" '
            f'ctrlrange="{_RANGES[j][0]} {_RANGES[j][1]}" '
            f'forcerange="{-_TORQUE[j]} {_TORQUE[j]}"/>' for j in JOINTS]
    rows += [f'<position name="{f}" joint="{f}" kp="300" dampratio="1" forcerange="-12 12" '
             f'ctrlrange="0 {MAX_OPENING / 2}"/>' for f in FINGERS]
    return "\n".join(rows)


def _inline(arm: Arm) -> tuple[str, str, str]:
    return (arm_mjcf(arm.base), arm_actuators_mjcf(),
            '<exclude body1="finger_l" body2="finger_r"/>')


#: The arm, declared: base on its pedestal at ``layout.ARM_BASE``; it reaches the whole
#: table (its far edge is 1.3 m from the base); the front finger's knuckle pushes (pad
#: thickness plus knuckle ahead of the grip site), turned: the pad's half width.
ARM = Arm(name="gambit", joints=JOINTS, fingers=FINGERS, grip_site=GRIP_SITE,
          home=tuple(HOME), ready=tuple(READY), base=layout.ARM_BASE,
          reach=UPPER_ARM + FOREARM + HAND, max_opening=MAX_OPENING,
          finger_closed=(0.0, 0.0), finger_open=(MAX_OPENING / 2, MAX_OPENING / 2),
          push_front=0.01 + KNUCKLE, push_side=0.03,
          source="likeme (written for the project, after the paper's Gambit)",
          licence="likeme's own (the project's licence)", mjcf=_inline)
