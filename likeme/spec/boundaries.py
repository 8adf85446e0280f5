"""The lines between regions on the table: where a scene draws its region lines and an
overlay its boundaries (the edges of half-planes and bands, clipped to the table)."""

from __future__ import annotations

import numpy as np

from likeme.spec.domain_spec import DomainSpec
from likeme.spec.shapes import Band, Disc, HalfPlane

__all__ = ["boundary_segments"]

_STEP = 0.001  # [m] resolution of the chord through a polygon table


def _lines(domain: DomainSpec) -> list[tuple[np.ndarray, float]]:
    """The distinct lines unit(n) . xy = c bounding on-table half-planes and bands."""
    lines: list[tuple[np.ndarray, float]] = []
    for region in domain.regions.values():
        shape = region.shape
        if not isinstance(shape, HalfPlane | Band):
            continue
        n = np.asarray(shape.normal, float) / np.linalg.norm(shape.normal)
        for c in (shape.offset,) if isinstance(shape, HalfPlane) else (shape.low, shape.high):
            if not any(np.allclose(n * s, m) and np.isclose(c * s, d)
                       for m, d in lines for s in (1, -1)):
                lines.append((n, float(c)))
    return lines


def boundary_segments(domain: DomainSpec) -> list[tuple[np.ndarray, np.ndarray]]:
    """Each boundary line's chord across the table: (start (2,), end (2,)) [m]."""
    out = []
    table = domain.geometry
    for n, c in _lines(domain):
        t = np.array([n[1], -n[0]])
        if isinstance(table.outline, Disc):  # the chord, exactly
            o = np.asarray(table.outline.centre)
            gap = table.outline.radius ** 2 - (c - o @ n) ** 2
            if gap <= 0:
                continue
            lo, hi = float(o @ t) - np.sqrt(gap), float(o @ t) + np.sqrt(gap)
        else:
            s = np.arange(-2 * table.radius, 2 * table.radius, _STEP)
            on = s[np.asarray(table.contains(c * n + s[:, None] * t))]
            if len(on) < 2:
                continue
            lo, hi = float(on[0]), float(on[-1])
        out.append((c * n + lo * t, c * n + hi * t))
    return out
