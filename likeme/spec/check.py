"""Whole-domain geometry checks: the regions cover the plane, do not overlap, none is
empty, and each spawn area lies in its own region.

Checked on a grid of ``GRID_STEP`` over the table's bounding box grown by
``GRID_MARGIN``; two regions overlap when a grid point lies deeper than
``OVERLAP_TOLERANCE`` inside both (shared boundaries are fine: the earlier state wins).
Depths are taken to ``CHECK_REACH`` only (all the check compares), which keeps a
polygon's cost about linear in the grid's points.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from likeme.base.errors import DomainError
from likeme.spec.regions import Region
from likeme.spec.table import Table
from likeme.spec.values import Where

__all__ = ["check_regions", "GRID_STEP", "GRID_MARGIN", "OVERLAP_TOLERANCE", "MAX_GRID_POINTS",
           "CHECK_REACH"]

GRID_STEP = 0.005          # [m] spacing of the check grid
GRID_MARGIN = 0.3          # [m] the grid reaches this far beyond the table's bounding box
OVERLAP_TOLERANCE = 0.002  # [m] depth inside two regions that counts as an overlap
CHECK_REACH = 2 * GRID_STEP  # [m] depths beyond this are clipped: > OVERLAP_TOLERANCE
_SPAWN_SEED = 0            # the fixed seed of the spawn check (the check is deterministic)
MAX_GRID_POINTS = 1_000_000  # the check grid's size limit: a table ~4 m across; bounds memory


def _grid(table: Table, where: Where) -> np.ndarray:
    x0, x1, y0, y1 = table.bounds()
    cells = ((x1 - x0 + 2 * GRID_MARGIN) / GRID_STEP + 1) * ((y1 - y0 + 2 * GRID_MARGIN)
                                                             / GRID_STEP + 1)
    if not np.isfinite(cells) or cells > MAX_GRID_POINTS:
        raise where.error("table", f"is too large to check ({x1 - x0:.3g} x {y1 - y0:.3g} m; "
                          f"at most {MAX_GRID_POINTS} grid points of {GRID_STEP} m)")
    xs = np.arange(x0 - GRID_MARGIN, x1 + GRID_MARGIN + GRID_STEP / 2, GRID_STEP)
    ys = np.arange(y0 - GRID_MARGIN, y1 + GRID_MARGIN + GRID_STEP / 2, GRID_STEP)
    return np.stack(np.meshgrid(xs, ys), -1).reshape(-1, 2)


def check_regions(where: Where, states: Sequence[str], regions: Sequence[Region],
                  table: Table) -> None:
    """Raise a DomainError naming the first region problem found."""
    grid = _grid(table, where)
    edge = np.asarray(table.outline.depth(grid, reach=CHECK_REACH))  # once for all regions
    depth = np.stack([r.depth(grid, edge, reach=CHECK_REACH) for r in regions])
    inside = depth >= 0.0
    none = ~inside.any(axis=0)
    if none.any():
        x, y = grid[np.argmax(none)]
        raise where.error("regions", f"no region holds the point ({x:.3f}, {y:.3f}) [m]; "
                          "every point must have a state (add a region with "
                          "shape = \"outside\" for beyond the table)")
    deep = depth > OVERLAP_TOLERANCE
    both = deep.sum(axis=0) >= 2
    if both.any():
        p = int(np.argmax(both))
        a, b = (states[i] for i in np.flatnonzero(deep[:, p])[:2])
        x, y = grid[p]
        raise where.error(f"regions.{b}", f"overlaps regions.{a} (both hold "
                          f"({x:.3f}, {y:.3f}) [m])")
    first = np.argmax(inside, axis=0)
    for i, state in enumerate(states):
        if not np.any(first == i):
            raise where.error(f"regions.{state}", "is empty: no point of the plane is in it "
                              "(or earlier regions cover it)")
    rng = np.random.default_rng(_SPAWN_SEED)
    for i, (state, region) in enumerate(zip(states, regions, strict=True)):
        try:
            xy = region.sample(rng)
        except DomainError as exc:
            raise where.error(f"regions.{state}.spawn", str(exc)) from None
        got = int(np.argmax([bool(r.contains(xy)) for r in regions]))
        if got != i:
            raise where.error(f"regions.{state}.spawn", f"holds ({xy[0]:.3f}, {xy[1]:.3f}), "
                              f"which is in regions.{states[got]}")
