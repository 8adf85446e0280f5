"""Plane shapes in the table frame: half-planes, bands, rectangles, discs, polygons.

Every shape answers ``depth(xy)``: a signed distance-like measure [m], positive inside,
zero on the boundary, negative outside (exact Euclidean distance for discs, half-planes,
bands and polygons; for rectangles the distance to the nearest side line). ``xy`` is
(..., 2) [m]; the answer is (...). A shape is *closed*: ``depth >= 0`` is inside.
``depth(xy, reach=r)`` clips the depth to ``[-r, r]`` [m] (the same signs), which a
polygon computes in about linear time on many points (``likeme.spec.polygon``).
Shapes are frozen dataclasses of plain floats, so they compare, hash and round-trip.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from likeme.spec.polygon import polygon_depth

__all__ = ["HalfPlane", "Band", "Rectangle", "Disc", "Polygon", "Shape", "SHAPES", "Outline",
           "OUTLINES", "SIGN_REACH"]

#: The reach [m] of a depth wanted only for its sign (inside or not): any positive one
#: gives the same signs; a short one keeps a polygon's cost low on many points.
SIGN_REACH = 1e-3


def _xy(xy) -> np.ndarray:
    return np.asarray(xy, dtype=float)


def _clip(depth: np.ndarray, reach: float) -> np.ndarray:
    return depth if math.isinf(reach) else np.clip(depth, -reach, reach)


def _unit(normal: tuple[float, float]) -> np.ndarray:
    n = np.asarray(normal, dtype=float)
    return n / np.linalg.norm(n)


class _Normal:
    """A shape with a ``normal`` (2,) field, and its unit vector made once."""

    normal: tuple[float, float]

    @cached_property
    def unit(self) -> np.ndarray:
        """unit(normal) (2,), made once (not a field: not in eq, hash or to_dict)."""
        unit = _unit(self.normal)
        unit.flags.writeable = False
        return unit


@dataclass(frozen=True)
class HalfPlane(_Normal):
    """Points with ``unit(normal) . xy >= offset`` [m]."""

    normal: tuple[float, float]
    offset: float = 0.0

    def depth(self, xy, *, reach: float = math.inf) -> np.ndarray:
        return _clip(_xy(xy) @ self.unit - self.offset, reach)

    def to_dict(self) -> dict:
        return {"shape": "half_plane", "normal": list(self.normal), "offset": self.offset}


@dataclass(frozen=True)
class Band(_Normal):
    """A strip across the table: ``low <= unit(normal) . xy <= high`` [m]."""

    normal: tuple[float, float]
    low: float
    high: float

    def depth(self, xy, *, reach: float = math.inf) -> np.ndarray:
        t = _xy(xy) @ self.unit
        return _clip(np.minimum(t - self.low, self.high - t), reach)

    def to_dict(self) -> dict:
        return {"shape": "band", "normal": list(self.normal), "range": [self.low, self.high]}


@dataclass(frozen=True)
class Rectangle:
    """An axis-aligned rectangle: ``x[0] <= x <= x[1]`` and ``y[0] <= y <= y[1]`` [m]."""

    x: tuple[float, float]
    y: tuple[float, float]

    def depth(self, xy, *, reach: float = math.inf) -> np.ndarray:
        p = _xy(xy)
        return _clip(np.minimum(np.minimum(p[..., 0] - self.x[0], self.x[1] - p[..., 0]),
                                np.minimum(p[..., 1] - self.y[0], self.y[1] - p[..., 1])),
                     reach)

    def vertices(self) -> np.ndarray:
        (x0, x1), (y0, y1) = self.x, self.y
        return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])

    def to_dict(self) -> dict:
        return {"shape": "rectangle", "x": list(self.x), "y": list(self.y)}


@dataclass(frozen=True)
class Disc:
    """Points within ``radius`` [m] of ``centre`` (x, y) [m]."""

    centre: tuple[float, float]
    radius: float

    def depth(self, xy, *, reach: float = math.inf) -> np.ndarray:
        d = _xy(xy) - np.asarray(self.centre)
        return _clip(self.radius - np.hypot(d[..., 0], d[..., 1]), reach)

    def vertices(self, n: int = 120) -> np.ndarray:
        a = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
        return np.asarray(self.centre) + self.radius * np.stack([np.cos(a), np.sin(a)], 1)

    def to_dict(self) -> dict:
        return {"shape": "disc", "centre": list(self.centre), "radius": self.radius}


@dataclass(frozen=True)
class Polygon:
    """A simple polygon (convex or not) through ``points`` ((x, y) [m], in order)."""

    points: tuple[tuple[float, float], ...]

    def depth(self, xy, *, reach: float = math.inf) -> np.ndarray:
        return polygon_depth(self.vertices(), _xy(xy), reach=reach)

    def vertices(self) -> np.ndarray:
        return np.asarray(self.points, dtype=float)

    def to_dict(self) -> dict:
        return {"shape": "polygon", "points": [list(p) for p in self.points]}


Shape = HalfPlane | Band | Rectangle | Disc | Polygon
SHAPES = ("half_plane", "band", "rectangle", "disc", "polygon", "outside")

#: The bounded shapes, which may also be a table's outline: each has ``vertices()``,
#: the (N, 2) points along its edge [m] in order (what the table's drawing, reach and
#: the simulator's table top fall back on when there is no exact shortcut for it).
Outline = Rectangle | Disc | Polygon
OUTLINES = ("disc", "rectangle", "polygon")
