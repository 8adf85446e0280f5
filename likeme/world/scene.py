"""The tabletop scene as MJCF, built in code from primitives (no meshes, no assets).

Floor; a round table (``layout.TABLE_RADIUS``) with a blue line along the x axis between
the ``left`` (y > 0) and ``right`` (y < 0) regions (it collides as an invisible 30 cm
thick disc, ``GROUP_COLLISION``, so deep contacts never push objects through a thin top);
a low off-table shelf at ``layout.OFF_TABLE_CENTRE``; the arm on a pedestal at
``layout.ARM_BASE``; the objects; the Kinect and the human's hand. Lights cast no shadows.

Physics: 2 ms steps; ``implicit`` integration (``implicitfast`` let spinning objects that
land on the floor gain energy until they diverged); elliptic friction cones with
``impratio`` 3 (grasps do not creep); libccd for convex pairs (MuJoCo's native CCD made
bogus deep box-cylinder contacts that threw objects off the table).
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco

from likeme.world import arm, camera, human, layout, objects

__all__ = ["scene_mjcf", "build_model", "TIMESTEP", "GROUP_COLLISION"]

TIMESTEP = 0.002  # [s]
GROUP_COLLISION = 4  # invisible collision-only static geoms (not rendered by default)


def _static() -> str:
    g = layout.GROUP_STATIC
    r, h = layout.TABLE_RADIUS, layout.TABLE_HEIGHT
    sx, sy = layout.OFF_TABLE_CENTRE
    sz = layout.OFF_TABLE_SHELF_Z
    bx, by = layout.ARM_BASE
    fric = 'friction="0.3 0.005 0.0001"'
    return f"""
<geom name="floor" type="plane" size="3 3 0.1" pos="0 0 {-h}" rgba="0.42 0.40 0.38 1"
      group="{g}" {fric}/>
<geom name="table_top" type="cylinder" size="{r} 0.02" pos="0 0 -0.02"
      rgba="0.66 0.68 0.72 1" group="{g}" contype="0" conaffinity="0"/>
<geom name="table_solid" type="cylinder" size="{r} 0.15" pos="0 0 -0.15" group="{GROUP_COLLISION}"
      rgba="0 0 0 0" {fric}/>
<geom name="table_leg" type="cylinder" size="0.06 {(h - 0.04) / 2}" pos="0 0 {-(h + 0.04) / 2}"
      rgba="0.35 0.35 0.37 1" group="{g}" contype="0" conaffinity="0"/>
<geom name="region_line" type="box" size="{r - 0.005} 0.006 0.0006" pos="0 0 0.0006"
      rgba="0.10 0.25 0.85 1" group="{g}" contype="0" conaffinity="0"/>
<geom name="shelf" type="box" size="0.18 0.15 0.015" pos="{sx} {sy} {sz - 0.015}"
      rgba="0.62 0.60 0.56 1" group="{g}" {fric}/>
<geom name="shelf_post" type="cylinder" size="0.03 {(h + sz) / 2}"
      pos="{sx} {sy} {(-h + sz - 0.03) / 2}" rgba="0.35 0.35 0.37 1" group="{g}"
      contype="0" conaffinity="0"/>
<geom name="arm_pedestal" type="cylinder" size="0.1 {h / 2}" pos="{bx} {by} {-h / 2}"
      rgba="0.30 0.30 0.32 1" group="{g}" contype="0" conaffinity="0"/>
<light name="sun" directional="true" pos="0 0 3" dir="0 0.2 -1" diffuse="0.5 0.5 0.5"
       specular="0.1 0.1 0.1" castshadow="false"/>
<light name="fill" directional="true" pos="0 0 3" dir="0.3 -0.2 -1" diffuse="0.2 0.2 0.2"
       specular="0 0 0" castshadow="false"/>"""


def scene_mjcf(items: Sequence[tuple[str, str]]) -> str:
    """The whole scene for objects ``items`` = [(name, kind), ...] as an MJCF string."""
    bodies = "\n".join(objects.object_mjcf(name, kind) for name, kind in items)
    return f"""<mujoco model="likeme_tabletop">
<compiler angle="radian" autolimits="true"/>
<option timestep="{TIMESTEP}" integrator="implicit" cone="elliptic" impratio="3">
  <flag nativeccd="disable"/></option>
<visual><global offwidth="640" offheight="480"/><quality shadowsize="0"/>
  <headlight ambient="0.3 0.3 0.3" diffuse="0.1 0.1 0.1"/></visual>
<worldbody>
{_static()}
{arm.arm_mjcf()}
{bodies}
{camera.kinect_mjcf()}
{human.hand_mjcf()}
</worldbody>
<contact><exclude body1="finger_l" body2="finger_r"/></contact>
<actuator>
{arm.arm_actuators_mjcf()}
</actuator>
</mujoco>"""


def build_model(items: Sequence[tuple[str, str]]) -> mujoco.MjModel:
    """Compile the scene for ``items`` = [(name, kind), ...].

    Each object's rotational inertia is made isotropic (its mean principal moment):
    ``implicitfast`` integrates gyroscopic forces explicitly, which pumps energy into a
    tumbling asymmetric body until it diverges; an isotropic body has none.
    """
    model = mujoco.MjModel.from_xml_string(scene_mjcf(items))
    for name, _ in items:
        body = model.body(name).id
        model.body_inertia[body] = model.body_inertia[body].mean()
    return model
