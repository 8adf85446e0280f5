"""RGB-D frames, the camera model, and the recorded-frames folder format.

A recording is a folder::

    camera.json                        intrinsics, camera_to_table pose, table_radius, max_objects
    background.color.png               the empty table, 8-bit RGB
    background.depth.png               the empty table, 16-bit millimetres (0 = no reading)
    000000.color.png / 000000.depth.png, 000001..., in time order

The simulator writes it, a real-camera user records it, perception reads it.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from likeme.base.errors import CameraError, FrameError
from likeme.base.files import load_json, read_bounded, write_atomic

__all__ = ["Camera", "Frame", "validate_frame", "look_at", "MAX_PIXELS", "MAX_SIDE",
           "MAX_CAMERA_BYTES"]

MAX_SIDE = 16384  # [px] largest accepted image side
#: Largest accepted image [pixels], checked in camera.json and in every PNG header before
#: decoding: 4096 x 4096 (a 4K camera fits; decoded colour + depth are at most 80 MB).
MAX_PIXELS = 4096 * 4096
#: Largest camera.json read [bytes], checked before reading; a real one is ~1 KB.
MAX_CAMERA_BYTES = 1 << 20

_REQUIRED = ("width", "height", "fx", "fy", "cx", "cy", "camera_to_table", "table_radius",
             "max_objects")


@dataclass(frozen=True)
class Frame:
    """One registered RGB-D image.

    color: (H, W, 3) uint8, RGB.  depth: (H, W) uint16, millimetres, 0 = no reading.
    time: seconds since the recording started [s].
    """

    color: np.ndarray
    depth: np.ndarray
    time: float = 0.0


@dataclass(frozen=True)
class Camera:
    """A pinhole RGB-D camera and where it sits relative to the table.

    Intrinsics in pixels; ``camera_to_table`` is the (4, 4) pose of the camera in the
    table frame [m], camera axes as OpenCV's (x right, y down, z forward). The table
    frame has its origin at the centre of the table top, z up; ``left`` is y > 0.
    """

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    camera_to_table: np.ndarray
    table_radius: float = 0.6
    max_objects: int = 3
    extra: Mapping[str, Any] = field(default_factory=dict)
    #: this camera's table geometry per (grid step, table outline), made on first use by
    #: ``likeme.perception.table_grid.table_geometry``: owned by the camera, not the module
    geometry_memo: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __getstate__(self) -> dict:
        """A pickled camera (e.g. sent to a worker) leaves its memo behind."""
        return {**self.__dict__, "geometry_memo": {}}

    @property
    def intrinsics(self) -> np.ndarray:
        """The (3, 3) matrix K."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    def pixels_to_table(self, u: np.ndarray, v: np.ndarray, depth_m: np.ndarray) -> np.ndarray:
        """Back-project pixels (u right, v down) with depth along the optical axis [m]
        to table coordinates: (N, 3) [m]."""
        u = np.asarray(u, dtype=float).ravel()
        v = np.asarray(v, dtype=float).ravel()
        z = np.asarray(depth_m, dtype=float).ravel()
        cam = np.stack([(u - self.cx) / self.fx * z, (v - self.cy) / self.fy * z, z], axis=1)
        pose = np.asarray(self.camera_to_table, dtype=float)
        return cam @ pose[:3, :3].T + pose[:3, 3]

    def table_to_pixels(self, points: np.ndarray) -> np.ndarray:
        """Project (N, 3) table points [m] to (N, 2) pixels (u, v); NaN behind the camera."""
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        pose = np.asarray(self.camera_to_table, dtype=float)
        cam = (pts - pose[:3, 3]) @ pose[:3, :3]
        z = cam[:, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            uv = np.stack([self.fx * cam[:, 0] / z + self.cx, self.fy * cam[:, 1] / z + self.cy], 1)
        uv[z <= 1e-9] = np.nan
        return uv

    def to_json(self) -> dict[str, Any]:
        out = dict(self.extra)
        out.update(width=int(self.width), height=int(self.height), fx=float(self.fx),
                   fy=float(self.fy), cx=float(self.cx), cy=float(self.cy),
                   camera_to_table=np.asarray(self.camera_to_table, dtype=float).tolist(),
                   table_radius=float(self.table_radius), max_objects=int(self.max_objects))
        return out

    @classmethod
    def from_json(cls, data: Mapping[str, Any], where: str = "camera.json") -> Camera:
        """Validate and build; every problem is a CameraError naming ``where``."""
        if not isinstance(data, Mapping):
            raise CameraError(f"{where}: expected a JSON object, got {type(data).__name__}")
        missing = [k for k in _REQUIRED if k not in data]
        if missing:
            raise CameraError(f"{where}: missing key(s) {', '.join(missing)}; "
                              f"required: {', '.join(_REQUIRED)}")
        vals: dict[str, Any] = {}
        for key in ("width", "height", "max_objects"):
            vals[key] = _positive_int(data[key], key, where)
        for key, top in (("width", MAX_SIDE), ("height", MAX_SIDE), ("max_objects", 64)):
            if vals[key] > top:
                raise CameraError(f"{where}: {key} must be at most {top}, got {vals[key]}")
        if vals["width"] * vals["height"] > MAX_PIXELS:
            raise CameraError(f"{where}: a {vals['width']}x{vals['height']} image is more than "
                              f"the maximum of {MAX_PIXELS} pixels")
        for key in ("fx", "fy", "cx", "cy", "table_radius"):
            vals[key] = _finite_float(data[key], key, where)
        for key in ("fx", "fy", "table_radius"):
            if vals[key] <= 0:
                raise CameraError(f"{where}: {key} must be > 0, got {vals[key]}")
        pose = _pose(data["camera_to_table"], where)
        extra = {k: v for k, v in data.items() if k not in _REQUIRED}
        return cls(camera_to_table=pose, extra=extra, **vals)

    def save(self, path: str | Path) -> None:
        """Write camera.json atomically (likeme.base.files.write_atomic)."""
        write_atomic(path, json.dumps(self.to_json(), indent=1) + "\n", error=CameraError)

    @classmethod
    def load(cls, path: str | Path) -> Camera:
        """Read camera.json (at most MAX_CAMERA_BYTES, checked before reading)."""
        path = Path(path)
        raw = read_bounded(path, limit=MAX_CAMERA_BYTES, error=CameraError, what="camera file")
        data = load_json(raw, where=str(path), error=CameraError)
        return cls.from_json(data, where=str(path))


def _positive_int(value: object, key: str, where: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value <= 0:
        raise CameraError(f"{where}: {key} must be a positive integer, got {value!r}")
    return value


def _finite_float(value: object, key: str, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value):
        raise CameraError(f"{where}: {key} must be a finite number, got {value!r}")
    return float(value)


def _pose(value: Iterable[Any], where: str) -> np.ndarray:
    try:
        pose = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise CameraError(f"{where}: camera_to_table must be a 4x4 matrix of numbers") from None
    if pose.shape != (4, 4):
        raise CameraError(f"{where}: camera_to_table must be a finite 4x4 matrix, "
                          f"got shape {pose.shape}")
    if not np.all(np.isfinite(pose)):
        i, j = np.argwhere(~np.isfinite(pose))[0]
        raise CameraError(f"{where}: camera_to_table must be a finite 4x4 matrix, got "
                          f"{pose[i, j]} at row {i}, column {j}")
    rot = pose[:3, :3]
    if not np.allclose(rot @ rot.T, np.eye(3), atol=1e-3) or not np.allclose(pose[3], [0, 0, 0, 1]):
        raise CameraError(f"{where}: camera_to_table is not a rigid transform "
                          "(rotation not orthonormal or last row not 0 0 0 1)")
    return pose


def look_at(eye: Iterable[float], target: Iterable[float], *, up: Iterable[float] = (0, 0, 1),
            width: int = 640, height: int = 480, fx: float = 525.0, fy: float = 525.0,
            table_radius: float = 0.6, max_objects: int = 3) -> Camera:
    """A camera at ``eye`` looking at ``target`` (table frame [m]); ``up`` is up in the image."""
    eye_, tgt = np.asarray(eye, dtype=float), np.asarray(target, dtype=float)
    z = tgt - eye_
    z /= np.linalg.norm(z)
    u = np.asarray(up, dtype=float)
    y = -(u - (u @ z) * z)
    if np.linalg.norm(y) < 1e-9:
        raise CameraError(f"look_at: up {tuple(u)} is parallel to the viewing direction")
    y /= np.linalg.norm(y)
    x = np.cross(y, z)
    pose = np.eye(4)
    pose[:3, :3] = np.stack([x, y, z], axis=1)
    pose[:3, 3] = eye_
    return Camera(width=width, height=height, fx=fx, fy=fy, cx=(width - 1) / 2,
                  cy=(height - 1) / 2, camera_to_table=pose, table_radius=table_radius,
                  max_objects=max_objects)


def validate_frame(frame: Frame, camera: Camera | None = None, where: str = "frame") -> Frame:
    """Check a frame against the contract (and the camera's size); FrameError naming ``where``.

    color (H, W, 3) uint8 RGB, depth (H, W) uint16 [mm]; a float depth (e.g. with NaNs) is
    refused, not guessed at.
    """
    if not isinstance(frame, Frame):
        raise FrameError(f"{where}: expected a Frame, got {type(frame).__name__}")
    color, depth = frame.color, frame.depth
    if not isinstance(color, np.ndarray) or not isinstance(depth, np.ndarray):
        raise FrameError(f"{where}: color and depth must be numpy arrays")
    if depth.ndim != 2:
        raise FrameError(f"{where}: depth must be (H, W), got shape {depth.shape}")
    if depth.dtype != np.uint16:
        nan = " containing NaN" if depth.dtype.kind == "f" and np.isnan(depth).any() else ""
        raise FrameError(f"{where}: depth must be uint16 millimetres, got {depth.dtype}{nan}")
    if color.ndim != 3 or color.shape[2] != 3 or color.dtype != np.uint8:
        raise FrameError(f"{where}: color must be (H, W, 3) uint8 RGB, "
                         f"got shape {color.shape} {color.dtype}")
    if color.shape[:2] != depth.shape:
        raise FrameError(f"{where}: color is {color.shape[1]}x{color.shape[0]} but depth is "
                         f"{depth.shape[1]}x{depth.shape[0]}")
    if camera is not None and depth.shape != (camera.height, camera.width):
        raise FrameError(f"{where}: image is {depth.shape[1]}x{depth.shape[0]} but the camera "
                         f"says {camera.width}x{camera.height}")
    return frame
