"""The table's outline in the table frame: a disc or a polygon (a rectangle is one).

The table frame: origin at the centre of the table top, z up, lengths [m]. The outline
is what "on the table" means for every region, for perception's table mask and for the
simulator's table top.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from likeme.spec.shapes import SIGN_REACH, Disc, Outline

__all__ = ["Table"]


@dataclass(frozen=True)
class Table:
    """outline: one of the bounded shapes, ``likeme.spec.shapes.Outline`` (closed: the
    edge is on the table)."""

    outline: Outline

    def contains(self, xy) -> np.ndarray | bool:
        """Whether each point (..., 2) [m] is on the table (edge included)."""
        inside = self.outline.depth(xy, reach=SIGN_REACH) >= 0.0
        return bool(inside) if np.ndim(inside) == 0 else inside

    def edge_distance(self, xy, *, reach: float = math.inf) -> np.ndarray | float:
        """Signed distance to the edge [m]: positive on the table, negative beyond it;
        clipped to +-``reach`` [m]."""
        d = self.outline.depth(xy, reach=reach)
        return float(d) if np.ndim(d) == 0 else d

    def support(self, direction) -> float:
        """How far the table reaches along ``direction`` (2,): max of p . unit(d) [m]."""
        d = np.asarray(direction, dtype=float)
        d = d / np.linalg.norm(d)
        if isinstance(self.outline, Disc):
            return float(np.asarray(self.outline.centre) @ d + self.outline.radius)
        return float(np.max(self.outline.vertices() @ d))

    def bounds(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) of the outline [m]."""
        v = self.outline.vertices()
        return (float(v[:, 0].min()), float(v[:, 0].max()),
                float(v[:, 1].min()), float(v[:, 1].max()))

    @property
    def radius(self) -> float:
        """The largest distance from the origin to the edge [m] (a disc's radius)."""
        return float(np.max(np.hypot(*self.outline.vertices().T)))

    def outline_points(self) -> np.ndarray:
        """(N, 2) points along the edge [m], in order (for drawing)."""
        return self.outline.vertices()

    def to_dict(self) -> dict:
        return self.outline.to_dict()
