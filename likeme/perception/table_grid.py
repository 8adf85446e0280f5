"""The table as a camera sees it on the segmentation grid: per-camera constants.

Every ``step``-th pixel's ray in the table frame, the table's mask (where the ray meets the
plane z = 0 inside the outline), the hand-seed region around it and the table's image
area, worked out once per camera, grid step and outline (``likeme.perception.segment``
uses them on every frame).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np

from likeme.base.errors import FrameError
from likeme.perception.frames import Camera
from likeme.spec import Disc, Table
from likeme.spec.shapes import SIGN_REACH

__all__ = ["TableGeometry", "table_geometry"]


@dataclass(frozen=True, eq=False)
class TableGeometry:
    """Per-camera constants on the grid of ``step``: the table disc mask (h, w) bool, the
    hand-seed region (outside the disc or on the image border) (h, w) uint8, table area
    [full-res px], the table-frame ray of every grid pixel (h, w, 3) (point = origin +
    depth_m * ray), the table's radius [m] (farthest edge point from the origin) and the
    full-res flat index of every grid pixel (h * w,) (its colour in a flat image)."""

    step: int
    table: np.ndarray
    outside: np.ndarray
    table_area_px: float
    table_grid_px: int
    rays: np.ndarray
    origin: np.ndarray
    radius: float = 0.0
    full_index: np.ndarray = field(default_factory=lambda: np.zeros(0, np.intp))


def table_geometry(camera: Camera, step: int = 2, table: Table | None = None) -> TableGeometry:
    """The TableGeometry of a camera; ``table``: the outline to mask (None: the disc of
    ``camera.table_radius``). Made once per camera, grid step and outline, and kept in the
    camera's own ``geometry_memo`` (a frozen camera: its geometry cannot go stale; the
    memo goes with the camera, nothing outlives it in this module)."""
    pose = np.asarray(camera.camera_to_table, dtype=float)
    key = (step, table, pose.tobytes())
    memo = camera.geometry_memo
    if key not in memo:
        memo[key] = _build_geometry(camera, pose, step, table)
    return memo[key]


def _build_geometry(camera: Camera, pose: np.ndarray, step: int,
                    outline: Table | None) -> TableGeometry:
    h, w = -(-camera.height // step), -(-camera.width // step)
    vs, us = np.mgrid[0:camera.height:step, 0:camera.width:step].astype(np.float64)
    cam = np.stack([(us - camera.cx) / camera.fx, (vs - camera.cy) / camera.fy,
                    np.ones_like(us)], axis=-1)
    rays = (cam @ pose[:3, :3].T).astype(np.float32)
    # the table disc: where each grid pixel's ray meets the plane z = 0
    with np.errstate(divide="ignore", invalid="ignore"):
        s = -pose[2, 3] / rays[..., 2]
        hit = pose[:3, 3] + s[..., None] * rays
    if outline is None or outline.outline == Disc((0.0, 0.0), camera.table_radius):
        table = (s > 0) & (np.hypot(hit[..., 0], hit[..., 1]) <= camera.table_radius)
    else:
        with np.errstate(invalid="ignore"):
            edge = np.nan_to_num(outline.edge_distance(hit[..., :2], reach=SIGN_REACH),
                                 nan=-1.0)
        table = (s > 0) & (edge >= 0)
    inner = cv2.erode(table.astype(np.uint8), np.ones((3, 3), np.uint8), borderValue=0)
    outside = (1 - inner).astype(np.uint8)
    outside[[0, -1], :] = 1
    outside[:, [0, -1]] = 1
    area = float(table.sum()) * step * step
    if area <= 0:
        raise FrameError("camera.json: the table disc is not in the camera's view "
                         "(check camera_to_table and table_radius)")
    return TableGeometry(step=step, table=table, outside=outside, table_area_px=area,
                         table_grid_px=int(table.sum()),
                         rays=rays.reshape(h, w, 3), origin=pose[:3, 3].astype(np.float32),
                         radius=camera.table_radius if outline is None else outline.radius,
                         full_index=(vs * camera.width + us).astype(np.intp).ravel())
