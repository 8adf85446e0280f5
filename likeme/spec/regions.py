"""Regions: the part of the table frame each state covers, and where objects go there.

A region is a shape clipped to the table (``on_table``), or *outside the table* (the
complement of the table's outline). Regions are closed; a point on a boundary shared by
two regions belongs to the earlier state in domain order (``RegionMap.state_index``),
so every point of the plane has exactly one state.

- ``centre`` (2,) [m]: where a place aims and the human puts a demonstrated object (an
  outside region's centre is its landing spot, e.g. a shelf beside the table).
- ``reachable``: whether the robot can act on an object in the region.
- ``spawn``: where ``sample`` draws starting poses, an axis-aligned box ``x``, ``y``
  [m] (each ``[from, to]``, drawn as ``from + (to - from) * u`` -- so a mirrored region
  given mirrored ranges gets mirrored seeded poses) and optionally ``max_radius`` from
  the origin [m] and ``margin`` [m] inside the region; default: the region's bounding
  box on the table with points at least ``SPAWN_MARGIN`` inside the region and the table
  (outside regions: the box of half-width ``OUTSIDE_SPAWN`` around the centre).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from likeme.base.errors import DomainError
from likeme.spec.shapes import SIGN_REACH, Band, HalfPlane, Shape
from likeme.spec.table import Table

__all__ = ["Region", "Spawn", "SPAWN_MARGIN", "OUTSIDE_SPAWN", "MAX_SAMPLE_TRIES"]

SPAWN_MARGIN = 0.08    # [m] default: starting poses this far inside region and table edge
OUTSIDE_SPAWN = 0.06   # [m] default half-width of an outside region's spawn box
MAX_SAMPLE_TRIES = 10_000  # rejection-sampling tries before a spawn area counts as empty


@dataclass(frozen=True)
class Spawn:
    """x, y: [from, to] ranges [m]; max_radius: from the table-frame origin [m] (None: no limit);
    margin: required depth inside the region and the table [m]."""

    x: tuple[float, float]
    y: tuple[float, float]
    max_radius: float | None = None
    margin: float = 0.0

    def to_dict(self) -> dict:
        d = {"x": list(self.x), "y": list(self.y), "margin": self.margin}
        if self.max_radius is not None:
            d["max_radius"] = self.max_radius
        return d


@dataclass(frozen=True)
class Region:
    """shape: a Shape, or None for outside the table; table: the table it is clipped to."""

    shape: Shape | None
    table: Table
    centre: tuple[float, float]
    reachable: bool
    spawn: Spawn

    @property
    def on_table(self) -> bool:
        return self.shape is not None

    def depth(self, xy, edge: np.ndarray | None = None, *,
              reach: float = math.inf) -> np.ndarray:
        """Signed depth inside the region [m] (the table's edge included), (..., 2) -> (...),
        clipped to +-``reach`` [m]; ``edge``: the table outline's depth at ``xy`` (clipped
        to the same reach), if known."""
        edge = np.asarray(self.table.outline.depth(xy, reach=reach) if edge is None else edge)
        if self.shape is None:
            return -edge
        return np.minimum(np.asarray(self.shape.depth(xy, reach=reach)), edge)

    def contains(self, xy) -> np.ndarray | bool:
        inside = self.depth(xy, reach=SIGN_REACH) >= 0.0
        return bool(inside) if np.ndim(inside) == 0 else inside

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        """A starting point (2,) [m] uniform over the spawn area within the region."""
        s = self.spawn
        for _ in range(MAX_SAMPLE_TRIES):
            xy = np.array([_draw(rng, s.x), _draw(rng, s.y)])
            if s.max_radius is not None and np.hypot(*xy) > s.max_radius:
                continue
            if self.depth(xy) >= s.margin:
                return xy
        raise DomainError(f"spawn area {s.to_dict()} holds no point of the region")

    def outward(self, xy) -> np.ndarray:
        """Unit direction (2,) from ``xy`` out of the table "away from" the rest of the
        domain: a half-plane's normal; a band's normal on the side of ``xy``; otherwise
        radially from the table centre."""
        if isinstance(self.shape, HalfPlane):
            return _unit(self.shape.normal)
        if isinstance(self.shape, Band):
            n = _unit(self.shape.normal)
            mid = 0.5 * (self.shape.low + self.shape.high)
            return n if float(np.asarray(xy) @ n) >= mid else -n
        r = np.asarray(xy, dtype=float)
        return r / np.linalg.norm(r) if np.linalg.norm(r) > 1e-9 else np.array([0.0, 1.0])

    def aim(self, xy, *, lateral_limit: float) -> np.ndarray:
        """Where a push from ``xy`` into this region aims (2,) [m]: for a half-plane or band,
        straight across its boundary (the point level with ``centre`` along the normal,
        keeping ``xy``'s coordinate along the boundary, clipped to +-``lateral_limit``);
        otherwise the centre."""
        if not isinstance(self.shape, HalfPlane | Band):
            return np.asarray(self.centre, dtype=float)
        n = _unit(self.shape.normal)
        t = np.array([n[1], -n[0]])
        along = np.clip(float(np.asarray(xy) @ t), -lateral_limit, lateral_limit)
        return along * t + float(np.asarray(self.centre) @ n) * n

    def to_dict(self) -> dict:
        d = self.shape.to_dict() if self.shape is not None else {"shape": "outside"}
        d.update(centre=list(self.centre), reachable=self.reachable, spawn=self.spawn.to_dict())
        return d


def _draw(rng: np.random.Generator, span: tuple[float, float]) -> float:
    """from + (to - from) * u: ``rng.uniform(from, to)`` bit for bit, in either order."""
    return span[0] + (span[1] - span[0]) * rng.random()


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)
