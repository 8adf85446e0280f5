"""The three object kinds: shapes and materials built from MJCF primitives.

What makes each kind behave as the paper describes is its geometry and friction, not dice:

- ``pear``: a wide body (9.6 cm, wider than the gripper's 9 cm opening) under a tapered,
  slippery neck. The gripper can only close on the neck, where the pads meet an upward-
  sloping surface with low friction, so the pear is squeezed down and out: place nearly
  always fails (``not_lifted``, or ``dropped`` when it slips on the way). Its wide body on
  a flat grippy foot slides rather than rolls, so pushing usually works.
- ``lemon``: smooth and near-spherical (a ball with two smaller end balls, 8.6 x 6 cm,
  low friction, rolling friction 3 mm). Grasped above its equator it is squeezed out; a
  rounded knuckle pushing it off-centre sends it rolling off the push line. Unreliable
  both ways.
- ``chicken``: a compact, grippy block (10 x 6 x 5.6 cm) that just fits the open
  gripper: grasps work unless the perceived pose is off by more than the ~1.5 cm
  clearance each side (a finger lands on it), and its flat faces square up against the
  pusher.

Randomisation per trial (``randomise``), uniform within these ranges, after restoring
the nominal values:

- sliding friction of each geom x ``FRICTION_SCALE`` (0.75 .. 1.25): more friction
  helps grasps of lemon and pear neck, and makes the chicken tip rather than slide.
- mass x ``MASS_SCALE`` (0.8 .. 1.2): heavier objects slip out of the grip more often.
- pose: uniform in the state's area (``layout`` regions, see ``tabletop``), yaw uniform.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import mujoco
import numpy as np

from likeme.world import layout

__all__ = ["KINDS", "Kind", "object_mjcf", "randomise", "rest_height", "FRICTION_SCALE",
           "MASS_SCALE"]

FRICTION_SCALE = (0.75, 1.25)
MASS_SCALE = (0.8, 1.2)


@dataclass(frozen=True)
class Kind:
    """One object kind.

    geoms: MJCF geom attributes (type, size, pos="0 0 z", friction), z measured up from
        the resting surface (the body frame itself is put at the centre of mass).
    mass: nominal total [kg].
    rgba: colour (not skin-like in HSV).  half_extent: (3,) half size of the bounding
        box in the body frame [m] (x is the major axis).  condim: contact dimension.
    """

    geoms: tuple[str, ...]
    mass: float
    rgba: str
    half_extent: tuple[float, float, float]
    condim: int = 4


KINDS: dict[str, Kind] = {
    "pear": Kind(
        geoms=('type="ellipsoid" size="0.036 0.036 0.008" pos="0 0 0.008" '
               'friction="0.7 0.01 0.001"',
               'type="ellipsoid" size="0.048 0.046 0.040" pos="0 0 0.040" '
               'friction="0.7 0.01 0.001"',
               'type="sphere" size="0.031" pos="0 0 0.088" friction="0.25 0.002 0.0001"',
               'type="sphere" size="0.019" pos="0 0 0.120" friction="0.25 0.002 0.0001"'),
        mass=0.22, rgba="0.62 0.76 0.22 1", half_extent=(0.048, 0.046, 0.0695)),
    "lemon": Kind(
        geoms=('type="sphere" size="0.030" pos="0 0 0.030" friction="0.26 0.005 0.003"',
               'type="sphere" size="0.019" pos="0.024 0 0.030" friction="0.26 0.005 0.003"',
               'type="sphere" size="0.019" pos="-0.024 0 0.030" friction="0.26 0.005 0.003"'),
        mass=0.11, rgba="0.95 0.92 0.12 1", half_extent=(0.043, 0.030, 0.030), condim=6),
    "chicken": Kind(
        geoms=('type="box" size="0.05 0.030 0.028" pos="0 0 0.028" friction="1.2 0.02 0.001"',),
        mass=0.15, rgba="0.93 0.88 0.78 1", half_extent=(0.05, 0.030, 0.028)),
}


def rest_height(kind: str) -> float:
    """Height of the kind's centre of mass above its resting surface [m] (upright)."""
    volumes = [_volume(g) for g in KINDS[kind].geoms]
    heights = [_height(g) for g in KINDS[kind].geoms]
    return float(np.dot(volumes, heights) / np.sum(volumes))


def object_mjcf(name: str, kind: str) -> str:
    """A free-joint ``<body>`` named ``name`` of the given kind, parked below the floor.

    The body frame sits at the centre of mass (geoms shifted down by ``rest_height``), so
    the free joint's linear and angular motion do not couple through an offset.
    """
    spec = KINDS[kind]
    density = spec.mass / sum(_volume(g) for g in spec.geoms)
    com = rest_height(kind)
    geoms = "\n".join(
        f'<geom name="{name}_g{i}" {_shift(g, -com)} density="{density:.3f}" '
        f'rgba="{spec.rgba}" group="{layout.GROUP_OBJECTS}" condim="{spec.condim}" '
        'solref="0.01 1"/>'
        for i, g in enumerate(spec.geoms))
    return f'<body name="{name}" pos="0 0 -5"><freejoint name="{name}"/>\n{geoms}\n</body>'


_POS = re.compile(r'pos="(\S+) (\S+) (\S+)"')


def _height(geom: str) -> float:
    return float(_POS.search(geom).group(3))


def _shift(geom: str, dz: float) -> str:
    return _POS.sub(lambda m: f'pos="{m.group(1)} {m.group(2)} {float(m.group(3)) + dz:.6f}"',
                    geom)


def _volume(geom: str) -> float:
    """Volume of a geom given as MJCF attributes [m^3] (sphere, ellipsoid, box, cylinder)."""
    attrs = dict(re.findall(r'(\w+)="([^"]*)"', geom))
    kind = attrs["type"]
    size = [float(v) for v in attrs["size"].split()]
    if kind == "sphere":
        return 4 / 3 * np.pi * size[0] ** 3
    if kind == "ellipsoid":
        return 4 / 3 * np.pi * size[0] * size[1] * size[2]
    if kind == "box":
        return 8 * size[0] * size[1] * size[2]
    return np.pi * size[0] ** 2 * 2 * size[1]  # cylinder


def randomise(model: mujoco.MjModel, nominal: mujoco.MjModel, name: str,
              rng: np.random.Generator) -> None:
    """Restore ``name``'s friction and mass from ``nominal``, then scale them randomly."""
    body = model.body(name).id
    geoms = np.flatnonzero(model.geom_bodyid == body)
    model.geom_friction[geoms] = nominal.geom_friction[geoms]
    model.geom_friction[geoms, 0] *= rng.uniform(*FRICTION_SCALE, size=len(geoms))
    scale = rng.uniform(*MASS_SCALE)
    model.body_mass[body] = nominal.body_mass[body] * scale
    model.body_inertia[body] = nominal.body_inertia[body] * scale
