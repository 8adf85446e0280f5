"""[table] and [regions.*] of a domain file -> Table and Regions (see ``likeme.spec``)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from likeme.base.limits import MAX_POLYGON_POINTS
from likeme.spec import values as v
from likeme.spec.polygon import crossing_edges
from likeme.spec.regions import OUTSIDE_SPAWN, SPAWN_MARGIN, Region, Spawn
from likeme.spec.shapes import (
    OUTLINES,
    SHAPES,
    Band,
    Disc,
    HalfPlane,
    Outline,
    Polygon,
    Rectangle,
    Shape,
)
from likeme.spec.table import Table

__all__ = ["parse_table", "parse_region", "check_centre", "MIN_NORMAL"]

#: Shortest normal vector accepted [m]: shorter ones have no reliable direction.
MIN_NORMAL = 1e-9

_SHAPE_KEYS = {"half_plane": ("normal", "offset"), "band": ("normal", "range"),
               "rectangle": ("x", "y"), "disc": ("centre", "radius"), "polygon": ("points",),
               "outside": ()}
_REQUIRED = {**_SHAPE_KEYS, "half_plane": ("normal",), "disc": ("radius",)}
_REGION_KEYS = ("shape", "reachable", "centre", "spawn")
_CENTROID_REACH = 0.01  # [m] depths past the spawn margin plus this need not be exact


def parse_table(where: v.Where, raw: Any) -> Table:
    d = v.table(where, "table", raw)
    shape = v.name(where, "table.shape", d.get("shape"), OUTLINES, "table shape")
    v.keys(where, "table", d, ("shape", *_SHAPE_KEYS[shape]), _REQUIRED[shape])
    outline = _shape(where, "table", shape, d)
    assert isinstance(outline, Outline)   # OUTLINES
    return Table(outline)


def parse_region(where: v.Where, state: str, raw: Any, table: Table) -> Region:
    key = f"regions.{state}"
    d = v.table(where, key, raw)
    shape_name = v.name(where, f"{key}.shape", d.get("shape"), SHAPES, "region shape")
    if shape_name == "disc":  # a disc's own centre is its 'centre'; where objects go too
        allowed: tuple[str, ...] = (*_REGION_KEYS, "radius")
    else:
        allowed = (*_REGION_KEYS, *_SHAPE_KEYS[shape_name])
    v.keys(where, key, d, allowed, ("shape", *_REQUIRED[shape_name]))
    shape = None if shape_name == "outside" else _shape(where, key, shape_name, d)
    reachable = v.flag(where, f"{key}.reachable", d.get("reachable", shape is not None))
    if "centre" in d:
        centre = v.point(where, f"{key}.centre", d["centre"])
    elif shape is None:
        raise where.error(key, "an outside region needs centre = [x, y] (where objects "
                               "put off the table land)")
    else:
        centre = None
    region = Region(shape=shape, table=table, centre=centre or (0.0, 0.0),
                    reachable=reachable, spawn=Spawn(x=(0.0, 1.0), y=(0.0, 1.0)))
    spawn = _spawn(where, f"{key}.spawn", d.get("spawn"), region)
    region = Region(shape=shape, table=table, centre=centre or _centroid(region, spawn),
                    reachable=reachable, spawn=spawn)
    return region


def check_centre(where: v.Where, state: str, region: Region) -> None:
    """A region's given centre must be in it: on the table for a region on it, off the
    table for an outside one (checked once the regions themselves are sound)."""
    if not region.contains(region.centre):
        place = "on the table, inside the region" if region.on_table else "off the table"
        raise where.error(f"regions.{state}.centre", f"{list(region.centre)} is not in the "
                                                     f"region: a centre is where objects are "
                                                     f"put, {place}")


def _shape(where: v.Where, key: str, shape: str, d: Mapping[str, Any]) -> Shape:
    if shape == "half_plane":
        normal = _normal(where, f"{key}.normal", d["normal"])
        return HalfPlane(normal, v.number(where, f"{key}.offset", d.get("offset", 0.0)))
    if shape == "band":
        lo, hi = v.interval(where, f"{key}.range", d["range"])
        return Band(_normal(where, f"{key}.normal", d["normal"]), lo, hi)
    if shape == "rectangle":
        return Rectangle(v.interval(where, f"{key}.x", d["x"]),
                         v.interval(where, f"{key}.y", d["y"]))
    if shape == "disc":
        return Disc(v.point(where, f"{key}.centre", d.get("centre", [0.0, 0.0])),
                    v.number(where, f"{key}.radius", d["radius"], positive=True))
    points = d["points"]
    if not isinstance(points, list) or len(points) < 3:
        raise where.error(f"{key}.points", f"must list at least 3 points [x, y], got {points!r}")
    if len(points) > MAX_POLYGON_POINTS:
        raise where.error(f"{key}.points", f"{len(points)} points, more than the limit of "
                                           f"{MAX_POLYGON_POINTS}")
    pts = tuple(v.point(where, f"{key}.points[{i}]", p) for i, p in enumerate(points))
    seen: dict[tuple[float, float], int] = {}
    for i, p in enumerate(pts):
        if p in seen:
            raise where.error(f"{key}.points[{i}]", f"repeats point {seen[p]} {list(p)}; "
                                                    "every vertex of a polygon is a new point")
        seen[p] = i
    poly = Polygon(pts)
    if abs(_area(pts)) < 1e-6:
        raise where.error(f"{key}.points", "the polygon encloses no area")
    crossing = crossing_edges(poly.vertices())
    if crossing is not None:
        i, j = crossing
        raise where.error(f"{key}.points", f"edge {_edge(i, len(pts))} meets edge "
                                           f"{_edge(j, len(pts))}; a polygon's edges may "
                                           "only share the vertex between neighbours "
                                           "(list the points in order around the outline)")
    return poly


def _edge(i: int, n: int) -> str:
    return f"points[{i}]-points[{(i + 1) % n}]"


def _normal(where: v.Where, key: str, raw: Any) -> tuple[float, float]:
    n = v.point(where, key, raw)
    if math.hypot(*n) < MIN_NORMAL:  # zero, or too short to have a direction in float64
        raise where.error(key, f"must not be the zero vector (length at least {MIN_NORMAL:g}),"
                               f" got {list(n)}")
    return n


def _area(pts) -> float:
    return 0.5 * sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(pts, pts[1:] + pts[:1],
                                                            strict=True))


def _spawn(where: v.Where, key: str, raw: Any, region: Region) -> Spawn:
    if raw is None:
        if region.shape is None:
            cx, cy = region.centre
            return Spawn(x=(cx - OUTSIDE_SPAWN, cx + OUTSIDE_SPAWN),
                         y=(cy - OUTSIDE_SPAWN, cy + OUTSIDE_SPAWN))
        x0, x1, y0, y1 = region.table.bounds()
        return Spawn(x=(x0, x1), y=(y0, y1), margin=SPAWN_MARGIN)
    d = v.table(where, key, raw)
    v.keys(where, key, d, ("x", "y", "max_radius", "margin"), ("x", "y"))
    radius = d.get("max_radius")
    return Spawn(x=v.span(where, f"{key}.x", d["x"]), y=v.span(where, f"{key}.y", d["y"]),
                 max_radius=None if radius is None else v.number(where, f"{key}.max_radius",
                                                                 radius, positive=True),
                 margin=v.number(where, f"{key}.margin", d.get("margin", 0.0), minimum=0.0))


def _centroid(region: Region, spawn: Spawn) -> tuple[float, float]:
    """The mean of the spawn area's points in the region: a default centre [m]."""
    xs = np.linspace(*spawn.x, 61)
    ys = np.linspace(*spawn.y, 61)
    grid = np.stack(np.meshgrid(xs, ys), -1).reshape(-1, 2)
    keep = region.depth(grid, reach=spawn.margin + _CENTROID_REACH) >= spawn.margin
    if spawn.max_radius is not None:
        keep &= np.hypot(*grid.T) <= spawn.max_radius
    if not keep.any():
        return (float(np.mean(spawn.x)), float(np.mean(spawn.y)))
    c = grid[keep].mean(axis=0)
    return (round(float(c[0]), 4), round(float(c[1]), 4))
