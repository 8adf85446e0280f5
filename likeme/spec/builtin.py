"""The built-in object kinds of the paper: pear, lemon and a rubber chicken.

What makes each behave as the paper describes is its geometry and friction, not dice:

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
"""

from __future__ import annotations

from likeme.spec.kinds import KindSpec, Primitive

__all__ = ["BUILTIN_KINDS"]

_PEAR_BODY = (0.7, 0.01, 0.001)
_PEAR_NECK = (0.25, 0.002, 0.0001)
_LEMON = (0.26, 0.005, 0.003)

BUILTIN_KINDS: dict[str, KindSpec] = {
    "pear": KindSpec(
        geoms=(Primitive("ellipsoid", (0.036, 0.036, 0.008), (0, 0, 0.008), _PEAR_BODY),
               Primitive("ellipsoid", (0.048, 0.046, 0.040), (0, 0, 0.040), _PEAR_BODY),
               Primitive("sphere", (0.031,), (0, 0, 0.088), _PEAR_NECK),
               Primitive("sphere", (0.019,), (0, 0, 0.120), _PEAR_NECK)),
        mass=0.22, rgba=(0.62, 0.76, 0.22, 1.0), builtin="pear"),
    "lemon": KindSpec(
        geoms=(Primitive("sphere", (0.030,), (0, 0, 0.030), _LEMON),
               Primitive("sphere", (0.019,), (0.024, 0, 0.030), _LEMON),
               Primitive("sphere", (0.019,), (-0.024, 0, 0.030), _LEMON)),
        mass=0.11, rgba=(0.95, 0.92, 0.12, 1.0), condim=6, builtin="lemon"),
    "chicken": KindSpec(
        geoms=(Primitive("box", (0.05, 0.030, 0.028), (0, 0, 0.028), (1.2, 0.02, 0.001)),),
        mass=0.15, rgba=(0.93, 0.88, 0.78, 1.0), builtin="chicken"),
}
