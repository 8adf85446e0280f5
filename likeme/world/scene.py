"""The tabletop scene as MJCF, built in code from the domain file (no assets but meshes
of kinds that name one).

Floor; the domain's table (a disc, a rectangle, or a convex polygon as a mesh prism)
with blue lines on the boundaries between its regions (half-planes' and bands' edges);
it collides as an invisible 30 cm thick solid, ``GROUP_COLLISION``, so deep contacts
never push objects through a thin top; a low shelf at the outside region's centre (where
objects put off the table land); the arm (``likeme.world.arms``) on a pedestal at its base; the
objects; the Kinect and the human's hand. Lights cast no shadows.

Physics: 2 ms steps; ``implicit`` integration (``implicitfast`` let spinning objects that
land on the floor gain energy until they diverged); elliptic friction cones with
``impratio`` 3 (grasps do not creep); libccd for convex pairs (MuJoCo's native CCD made
bogus deep box-cylinder contacts that threw objects off the table).
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from likeme.base.errors import DomainError
from likeme.spec import Disc, DomainSpec, Rectangle
from likeme.spec.boundaries import boundary_segments
from likeme.world import camera, human, layout, objects
from likeme.world.arms import Arm, get_arm
from likeme.world.quiet import quiet_mujoco

__all__ = ["scene_mjcf", "build_model", "TIMESTEP", "GROUP_COLLISION"]

TIMESTEP = 0.002  # [s]
GROUP_COLLISION = 4  # invisible collision-only static geoms (not rendered by default)


def _table(domain: DomainSpec, fric: str) -> str:
    g, h = layout.GROUP_STATIC, layout.TABLE_HEIGHT
    outline = domain.geometry.outline
    top = f'rgba="0.66 0.68 0.72 1" group="{g}" contype="0" conaffinity="0"'
    solid = f'group="{GROUP_COLLISION}" rgba="0 0 0 0" {fric}'
    if isinstance(outline, Disc):
        (cx, cy), r = outline.centre, outline.radius
        shape = [f'type="cylinder" size="{r} {{t}}" pos="{cx:g} {cy:g} {{z}}"']
    elif isinstance(outline, Rectangle):
        (x0, x1), (y0, y1) = outline.x, outline.y
        shape = [f'type="box" size="{(x1 - x0) / 2:g} {(y1 - y0) / 2:g} {{t}}" '
                 f'pos="{(x0 + x1) / 2:g} {(y0 + y1) / 2:g} {{z}}"']
    else:
        shape = ['type="mesh" mesh="table_{t}" pos="0 0 {z}"']
    top_geom = shape[0].format(t="0.02" if "mesh" not in shape[0] else "top", z="-0.02")
    solid_geom = shape[0].format(t="0.15" if "mesh" not in shape[0] else "solid", z="-0.15")
    return f"""
<geom name="table_top" {top_geom}
      {top}/>
<geom name="table_solid" {solid_geom} {solid}/>
<geom name="table_leg" type="cylinder" size="0.06 {(h - 0.04) / 2}" pos="0 0 {-(h + 0.04) / 2}"
      rgba="0.35 0.35 0.37 1" group="{g}" contype="0" conaffinity="0"/>
{_lines(domain)}"""


def _table_assets(domain: DomainSpec) -> str:
    """Mesh prisms of a polygon table (its convex hull), top 2 cm and solid 15 cm thick."""
    outline = domain.geometry.outline
    if isinstance(outline, Disc | Rectangle):
        return ""
    out = []
    for name, half in (("top", 0.02), ("solid", 0.15)):
        pts = [f"{x:g} {y:g} {z:g}" for x, y in outline.vertices() for z in (-half, half)]
        out.append(f'<mesh name="table_{name}" vertex="{" ".join(pts)}"/>')
    return "\n".join(out)


def _lines(domain: DomainSpec) -> str:
    """Thin blue strips along the region boundaries, clipped to the table."""
    out = []
    for i, (a, b) in enumerate(boundary_segments(domain)):
        (x, y), d = 0.5 * (a + b), b - a
        half = 0.5 * float(np.hypot(*d)) - 0.005
        yaw = float(np.arctan2(d[1], d[0]))
        orient = "" if np.isclose(np.sin(yaw), 0.0) else f' euler="0 0 {yaw:.6f}"'
        name = "region_line" if i == 0 else f"region_line{i}"
        out.append(f'<geom name="{name}" type="box" size="{half:g} 0.006 0.0006" '
                   f'pos="{_z(x)} {_z(y)} 0.0006"{orient} rgba="0.10 0.25 0.85 1" '
                   f'group="{layout.GROUP_STATIC}" contype="0" conaffinity="0"/>')
    return "\n".join(out)


def _z(v: float) -> str:
    return "0" if abs(v) < 1e-12 else f"{v:g}"


def _static(domain: DomainSpec, arm: Arm) -> str:
    g = layout.GROUP_STATIC
    h = layout.TABLE_HEIGHT
    outside = domain.outside_state
    if outside is None:
        raise DomainError(f"{domain.source}: the simulator needs an outside region "
                          "(shape = \"outside\"): its shelf stands at that region's centre")
    sx, sy = domain.regions[outside].centre
    sz = layout.OFF_TABLE_SHELF_Z
    bx, by = arm.base
    fric = 'friction="0.3 0.005 0.0001"'
    return f"""
<geom name="floor" type="plane" size="3 3 0.1" pos="0 0 {-h}" rgba="0.42 0.40 0.38 1"
      group="{g}" {fric}/>
{_table(domain, fric)}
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


def scene_mjcf(items: Sequence[tuple[str, str]], domain: DomainSpec,
               arm: Arm | None = None) -> str:
    """The whole scene for objects ``items`` = [(name, kind), ...] as an MJCF string; an
    arm built as an MjSpec (not inline MJCF) is left out (``build_model`` attaches it)."""
    arm = arm or get_arm(None)
    bodies_, actuators, excludes = arm.mjcf(arm) if arm.mjcf is not None else ("", "", "")
    kinds = {kind: domain.kinds[kind] for _, kind in items}
    bodies = "\n".join(objects.object_mjcf(name, domain.kinds[kind], kind_name=kind)
                       for name, kind in items)
    return f"""<mujoco model="likeme_tabletop">
<compiler angle="radian" autolimits="true"/>
<option timestep="{TIMESTEP}" integrator="implicit" cone="elliptic" impratio="3">
  <flag nativeccd="disable"/></option>
<visual><global offwidth="640" offheight="480"/><quality shadowsize="0"/>
  <headlight ambient="0.3 0.3 0.3" diffuse="0.1 0.1 0.1"/></visual>
<asset>
{_table_assets(domain)}
{objects.asset_mjcf(kinds)}
</asset>
<worldbody>
{_static(domain, arm)}
{bodies_}
{bodies}
{camera.kinect_mjcf()}
{human.hand_mjcf()}
</worldbody>
<contact>{excludes}</contact>
<actuator>
{actuators}
</actuator>
</mujoco>"""


def build_model(items: Sequence[tuple[str, str]], domain: DomainSpec,
                arm: Arm | None = None) -> mujoco.MjModel:
    """Compile the scene for ``items`` = [(name, kind), ...] with ``arm`` (default: the
    Gambit arm).

    Each object's rotational inertia is made isotropic (its mean principal moment):
    ``implicitfast`` integrates gyroscopic forces explicitly, which pumps energy into a
    tumbling asymmetric body until it diverges; an isotropic body has none.
    """
    quiet_mujoco()
    arm = arm or get_arm(None)
    xml = scene_mjcf(items, domain, arm)
    if arm.mjcf is not None:
        model = mujoco.MjModel.from_xml_string(xml)
    else:
        spec = mujoco.MjSpec.from_string(xml)
        arm.attach(spec)
        model = spec.compile()
    for name, _ in items:
        body = model.body(name).id
        model.body_inertia[body] = model.body_inertia[body].mean()
    return model
