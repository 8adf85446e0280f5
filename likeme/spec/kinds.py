"""Object kinds: shapes, materials and the randomisation ranges of exploration.

A kind is built from MuJoCo primitives (a union of ``box``, ``cylinder``, ``sphere``,
``capsule`` or ``ellipsoid`` geoms) or from a file (``mjcf``: an MJCF fragment of
``<geom>`` elements; ``mesh``: an STL/OBJ/MSH mesh). Sizes follow MuJoCo's ``size``
convention (half-lengths [m]: sphere (r,), capsule and cylinder (r, half_length), box
and ellipsoid (three half-sizes)); a geom's ``pos`` (x, y, z) [m] puts its centre with
z measured *up from the resting surface*. ``mass`` [kg] is the nominal total,
``friction`` MuJoCo's (sliding, torsional, rolling) default for geoms without their own,
``rgba`` the colour (keep it unlike skin in HSV). Each exploration trial restores the
nominal values and scales every geom's sliding friction by ``friction_scale`` and the
mass by ``mass_scale`` (uniform ranges).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Primitive", "KindSpec", "PRIMITIVES", "FRICTION_SCALE", "MASS_SCALE"]

PRIMITIVES = {"box": 3, "cylinder": 2, "sphere": 1, "capsule": 2, "ellipsoid": 3}
FRICTION_SCALE = (0.75, 1.25)  # default sliding-friction scale range per trial
MASS_SCALE = (0.8, 1.2)        # default mass scale range per trial


@dataclass(frozen=True)
class Primitive:
    """type: a key of PRIMITIVES; size: MuJoCo half-sizes [m]; pos: (x, y, z) [m], z up
    from the resting surface; friction: (sliding, torsional, rolling) or None."""

    type: str
    size: tuple[float, ...]
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    friction: tuple[float, float, float] | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "size", tuple(float(x) for x in self.size))
        object.__setattr__(self, "pos", tuple(float(x) for x in self.pos))
        if self.friction is not None:
            object.__setattr__(self, "friction", tuple(float(x) for x in self.friction))

    @property
    def volume(self) -> float:
        """[m^3]"""
        s = self.size
        if self.type == "sphere":
            return 4 / 3 * np.pi * s[0] ** 3
        if self.type == "ellipsoid":
            return 4 / 3 * np.pi * s[0] * s[1] * s[2]
        if self.type == "box":
            return 8 * s[0] * s[1] * s[2]
        if self.type == "capsule":
            return np.pi * s[0] ** 2 * 2 * s[1] + 4 / 3 * np.pi * s[0] ** 3
        return np.pi * s[0] ** 2 * 2 * s[1]  # cylinder

    @property
    def half_extent(self) -> tuple[float, float, float]:
        """Half size (3,) of the geom's axis-aligned box [m] (upright)."""
        s = self.size
        if self.type == "sphere":
            return (s[0], s[0], s[0])
        if self.type in ("capsule", "cylinder"):
            return (s[0], s[0], s[1] + (s[0] if self.type == "capsule" else 0.0))
        return (s[0], s[1], s[2])

    def to_dict(self) -> dict:
        d = {"type": self.type, "size": list(self.size), "pos": list(self.pos)}
        if self.friction is not None:
            d["friction"] = list(self.friction)
        return d


@dataclass(frozen=True)
class KindSpec:
    """One object kind (see the module docstring). builtin: the built-in definition it
    came from, if any; mjcf / mesh: resolved file paths (then ``geoms`` is empty)."""

    geoms: tuple[Primitive, ...]
    mass: float
    rgba: tuple[float, float, float, float]
    friction: tuple[float, float, float] = (1.0, 0.005, 0.0001)
    condim: int = 4
    friction_scale: tuple[float, float] = FRICTION_SCALE
    mass_scale: tuple[float, float] = MASS_SCALE
    builtin: str | None = None
    mjcf: str | None = None
    mesh: str | None = None
    mesh_scale: tuple[float, float, float] = (1.0, 1.0, 1.0)

    @property
    def rest_height(self) -> float:
        """Height of the centre of mass above the resting surface [m] (uniform density;
        0 for file kinds, whose bodies the simulator measures)."""
        if not self.geoms:
            return 0.0
        volumes = np.array([g.volume for g in self.geoms])
        return float(volumes @ np.array([g.pos[2] for g in self.geoms]) / volumes.sum())

    @property
    def half_extent(self) -> tuple[float, float, float]:
        """Half size (3,) of the union's bounding box about its footprint centre [m]."""
        if not self.geoms:
            return (0.0, 0.0, 0.0)
        lo = np.min([np.subtract(g.pos, g.half_extent) for g in self.geoms], axis=0)
        hi = np.max([np.add(g.pos, g.half_extent) for g in self.geoms], axis=0)
        x, y, z = (float(v) for v in 0.5 * (hi - lo))
        return x, y, z

    def to_dict(self) -> dict:
        d = {"mass": self.mass, "rgba": list(self.rgba), "friction": list(self.friction),
             "condim": self.condim, "friction_scale": list(self.friction_scale),
             "mass_scale": list(self.mass_scale)}
        if self.builtin is not None:  # the built-in's shape; the rest as overrides
            return {"builtin": self.builtin, **d}
        if self.geoms:
            d["geoms"] = [g.to_dict() for g in self.geoms]
        if self.mjcf is not None:
            d["mjcf"] = self.mjcf
        if self.mesh is not None:
            d.update(mesh=self.mesh, mesh_scale=list(self.mesh_scale))
        return d
