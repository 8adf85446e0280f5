"""The lab robot's camera: an RGB-D camera looking straight down at the table, and a
renderer that draws the objects (and a person's forearm) seen from above.

Every body is drawn as a vertical prism -- a cylinder's disc or a box's rectangle,
extruded from its bottom to its top -- whose top face is what the camera sees: with the
optical axis straight down, the depth of a pixel is the camera's height less the height
of the surface under it. The table is the domain's outline at z = 0, the floor beyond it
at ``FLOOR_Z``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from likeme.perception import Camera, Frame

__all__ = ["Prism", "Renderer", "overhead_camera", "render", "FLOOR_Z", "SKIN_RGB", "CAMERA_HEIGHT"]

CAMERA_HEIGHT = 1.5         # [m] above the table top, optical axis straight down
IMAGE = (160, 120)          # [px] width, height: a cup 8 cm across is ~7 px wide
FOCAL = 120.0               # [px] the view is 2.0 x 1.5 m at the table: table and floor
FLOOR_Z = -0.75             # [m] the floor below the table top
NOISE_MM = 2.0              # [mm] depth noise, a structured-light camera's at 1.5 m
SKIN_RGB = (222, 165, 135)  # a person's forearm: hue ~10 on OpenCV's scale, skin
TABLE_RGB = (150, 140, 120)  # a light wooden top: not skin (saturation too low)
FLOOR_RGB = (70, 70, 75)


@dataclass(frozen=True)
class Prism:
    """A vertical prism: a disc (``radius`` [m]) or a rectangle (``half`` (hx, hy) [m])
    centred at ``xy`` [m], spanning heights ``bottom``..``top`` [m]; colour RGB."""

    xy: tuple[float, float]
    bottom: float
    top: float
    color: tuple[int, int, int]
    radius: float | None = None
    half: tuple[float, float] | None = None

    def covers(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Whether each point (x, y) [m] is inside the footprint."""
        dx, dy = x - self.xy[0], y - self.xy[1]
        if self.radius is not None:
            return dx * dx + dy * dy <= self.radius ** 2
        assert self.half is not None
        return (np.abs(dx) <= self.half[0]) & (np.abs(dy) <= self.half[1])


def overhead_camera(*, table_radius: float) -> Camera:
    """The camera: IMAGE pixels, FOCAL focal length, CAMERA_HEIGHT above the table's
    centre; image right is the table's +x, image down its -y."""
    pose = np.eye(4)
    pose[:3, :3] = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]).T
    pose[:3, 3] = (0.0, 0.0, CAMERA_HEIGHT)
    width, height = IMAGE
    return Camera(width=width, height=height, fx=FOCAL, fy=FOCAL, cx=(width - 1) / 2,
                  cy=(height - 1) / 2, camera_to_table=pose, table_radius=table_radius)


class Renderer:
    """Draws frames of one camera over one table: the pixel grid and the empty table's
    heights and colours are worked out once, each frame then draws only its prisms.

    on_table(xy): whether points (..., 2) [m] are on the table (the domain's outline).
    """

    def __init__(self, camera: Camera, on_table: Callable[[np.ndarray], object]) -> None:
        self.camera = camera
        v, u = np.mgrid[0:camera.height, 0:camera.width].astype(float)
        self._du, self._dv = u - camera.cx, v - camera.cy   # (H, W) [px] from the centre
        x, y = self._ground(0.0)
        table = np.asarray(on_table(np.stack([x, y], -1)), dtype=bool)
        self._height = np.where(table, 0.0, FLOOR_Z)                          # (H, W) [m]
        self._color = np.where(table[..., None], np.array(TABLE_RGB, np.uint8),
                               np.array(FLOOR_RGB, np.uint8))              # (H, W, 3)

    def _ground(self, height: float) -> tuple[np.ndarray, np.ndarray]:
        """Table-frame (x, y) [m] each pixel's ray meets at ``height`` [m]: (H, W) each."""
        d = CAMERA_HEIGHT - height
        return self._du * d / self.camera.fx, -(self._dv * d) / self.camera.fy

    def frame(self, prisms: Sequence[Prism], *, rng: np.random.Generator) -> Frame:
        """The frame of the ``prisms`` (nearest the camera on top) over the table and the
        floor; depth with N(0, NOISE_MM) noise from ``rng``."""
        height, color = self._height.copy(), self._color.copy()
        for prism in sorted(prisms, key=lambda p: p.top):
            px, py = self._ground(prism.top)
            hit = prism.covers(px, py) & (prism.top > height)
            height[hit] = prism.top
            color[hit] = prism.color
        mm = (CAMERA_HEIGHT - height) * 1000.0 + rng.normal(0.0, NOISE_MM, height.shape)
        return Frame(color=color, depth=np.clip(np.round(mm), 1, 65535).astype(np.uint16))


def render(camera: Camera, on_table: Callable[[np.ndarray], object], prisms: Sequence[Prism],
           *, rng: np.random.Generator) -> Frame:
    """One frame of the ``prisms`` over the table (``Renderer(camera, on_table).frame``)."""
    return Renderer(camera, on_table).frame(prisms, rng=rng)
