"""Known-answer RGB-D frames without a camera: a ray-cast table disc over a floor, with
ellipsoids standing for objects and for a forearm reaching in. For tests, benchmarks and
trying the pipeline; not a simulator (see likeme.world for that).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from likeme.perception.frames import Camera, Frame

__all__ = ["Ellipsoid", "render", "arm_towards", "SKIN_RGB"]

SKIN_RGB = (222, 165, 135)    # hue ~ 10 (OpenCV scale), S ~ 100, V ~ 222: skin by default
TABLE_RGB = (118, 128, 150)   # bluish grey: never skin
FLOOR_RGB = (90, 96, 84)


@dataclass(frozen=True)
class Ellipsoid:
    """centre (x, y, z) [m] in the table frame; semi-axes (a, b, c) [m] along its own axes,
    rotated by ``yaw`` about z then ``pitch`` about its own y; color RGB."""

    centre: tuple[float, float, float]
    axes: tuple[float, float, float]
    color: tuple[int, int, int]
    yaw: float = 0.0
    pitch: float = 0.0

    def rotation(self) -> np.ndarray:
        cy, sy, cp, sp = np.cos(self.yaw), np.sin(self.yaw), np.cos(self.pitch), np.sin(self.pitch)
        rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
        ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
        return rz @ ry


def arm_towards(hand: Sequence[float], *, from_angle: float, length: float = 0.9,
                radius: float = 0.045, color: tuple[int, int, int] = SKIN_RGB) -> Ellipsoid:
    """A forearm whose tip is at ``hand`` (x, y, z) [m] reaching in from the table edge at
    polar angle ``from_angle`` [rad]; long enough to cross the edge of a 0.6 m table."""
    hx, hy, hz = hand
    d = np.array([np.cos(from_angle), np.sin(from_angle)])
    centre = np.array([hx, hy]) + d * (length / 2)
    return Ellipsoid(centre=(float(centre[0]), float(centre[1]), float(hz)),
                     axes=(length / 2, radius, radius), color=color,
                     yaw=float(from_angle))


def render(camera: Camera, shapes: Sequence[Ellipsoid] = (), *, floor_z: float = -0.75,
           rng: np.random.Generator | None = None, noise_mm: float = 0.0,
           dropout: float = 0.0, time: float = 0.0) -> Frame:
    """Ray-cast a frame: depth along the optical axis [mm] (+ N(0, noise_mm) and a
    ``dropout`` fraction of zero readings, from ``rng``), colour with simple shading."""
    pose = np.asarray(camera.camera_to_table, dtype=float)
    vs, us = np.mgrid[0:camera.height, 0:camera.width].astype(np.float64)
    cam = np.stack([(us - camera.cx) / camera.fx, (vs - camera.cy) / camera.fy,
                    np.ones_like(us)], -1)
    rays = cam @ pose[:3, :3].T
    o = pose[:3, 3]
    with np.errstate(divide="ignore", invalid="ignore"):
        s_table = -o[2] / rays[..., 2]
        s_floor = (floor_z - o[2]) / rays[..., 2]
    hit = o + s_table[..., None] * rays
    on_table = (s_table > 0) & (np.hypot(hit[..., 0], hit[..., 1]) <= camera.table_radius)
    depth = np.where(on_table, s_table, np.where(s_floor > 0, s_floor, np.inf))
    color = np.where(on_table[..., None], np.array(TABLE_RGB, float),
                     np.array(FLOOR_RGB, float))
    for shape in shapes:
        s, shade = _hit(shape, o, rays)
        nearer = s < depth
        depth = np.where(nearer, s, depth)
        color = np.where(nearer[..., None], np.array(shape.color, float) * shade[..., None],
                         color)
    mm = depth * 1000.0
    if rng is not None and noise_mm > 0:
        mm = mm + rng.normal(0.0, noise_mm, mm.shape)
    mm = np.where(np.isfinite(mm) & (mm > 0) & (mm < 65535), np.round(mm), 0)
    if rng is not None and dropout > 0:
        mm[rng.random(mm.shape) < dropout] = 0
    return Frame(color=np.clip(np.round(color), 0, 255).astype(np.uint8),
                 depth=mm.astype(np.uint16), time=time)


def _hit(shape: Ellipsoid, o: np.ndarray, rays: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    rot = shape.rotation()
    axes = np.asarray(shape.axes, float)
    p = ((o - np.asarray(shape.centre, float)) @ rot) / axes
    d = (rays @ rot) / axes
    a = np.einsum("...i,...i", d, d)
    b = 2 * (d @ p)
    c = p @ p - 1.0
    disc = b * b - 4 * a * c
    with np.errstate(invalid="ignore"):
        s = (-b - np.sqrt(disc)) / (2 * a)
    ok = (disc > 0) & (s > 0)
    s = np.where(ok, s, np.inf)
    local = p + np.where(ok, s, 0)[..., None] * d          # on the unit sphere
    normal = (local / axes) @ rot.T
    normal /= np.linalg.norm(normal, axis=-1, keepdims=True) + 1e-12
    view = -rays / np.linalg.norm(rays, axis=-1, keepdims=True)
    shade = 0.7 + 0.3 * np.clip(np.einsum("...i,...i", normal, view), 0, 1)
    return s, shade
