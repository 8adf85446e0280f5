"""The simulated Kinect: a Kinect v1-like RGB-D camera looking down on the table.

The camera sits on the robot's side of the table (the robot is at -x), high above it,
pitched a little towards +x so the whole table top and a margin around it are in view;
image right is the table's -y (``right`` region), image up is +x. Intrinsics come from
MuJoCo's vertical field of view (square pixels, principal point at the image centre),
the extrinsics from the camera's pose in the compiled model, converted from MuJoCo's
camera axes (looking along -z, y up) to OpenCV's (x right, y down, z forward).

Noise model (``noise=True``; every random number comes from the ``rng`` passed to
:meth:`Kinect.render`, so the same seed gives the same frame bit for bit):

- depth: Gaussian axial noise, sigma(z) = 1.2 mm + 1.9 mm * (z - 0.4 m)^2 / m^2
  (Nguyen, Izadi & Lovell 2012, Kinect v1; about 4.6 mm at the table), then rounded
  to whole millimetres;
- no reading (0) outside the working range 0.5-4.5 m or where no surface is hit;
- dropouts: 0.1 % of pixels at random, and 30 % of the pixels on a depth edge
  (a jump > 20 mm to a 4-neighbour), where a real Kinect loses its pattern;
- colour: uniform integer brightness noise in [-2, 2] grey levels per pixel.

With ``noise=False`` depth is only rounded to millimetres and range-clipped.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import mujoco
import numpy as np

from likeme.base.errors import CameraError, UnknownNameError
from likeme.perception.frames import Camera, Frame
from likeme.world import layout

__all__ = ["Kinect", "kinect_mjcf", "CAMERA_POS", "CAMERA_PITCH_DEG", "FOVY_DEG", "DEPTH_RANGE"]

CAMERA_POS = (-0.12, 0.0, 1.72)  # [m] in the table frame: above the table, on the robot's side
CAMERA_PITCH_DEG = 4.0           # [deg] optical axis tilted from straight down towards +x
FOVY_DEG = 43.0                  # [deg] Kinect v1 vertical field of view (horizontal ~57)
DEPTH_RANGE = (0.5, 4.5)         # [m] readings outside this range are 0 (no reading)

_SIGMA0, _SIGMA2, _Z0 = 1.2e-3, 1.9e-3, 0.4   # axial noise sigma(z) = s0 + s2 (z - z0)^2 [m]
_DROPOUT = 1e-3                  # share of pixels lost at random
_EDGE_JUMP, _EDGE_DROP = 0.020, 0.3   # depth edge [m] and share of edge pixels lost
_COLOR_NOISE = 2                 # brightness noise: uniform integers in [-2, 2] levels


def kinect_mjcf() -> str:
    """The ``<camera>`` element (for ``<worldbody>``) named ``layout.CAMERA_NAME``."""
    pitch = np.radians(CAMERA_PITCH_DEG)
    x_axis = (0.0, -1.0, 0.0)                         # image right = table -y
    y_axis = (np.cos(pitch), 0.0, np.sin(pitch))      # image up ~ table +x
    pos = " ".join(f"{v:.4f}" for v in CAMERA_POS)
    axes = " ".join(f"{v:.6f}" for v in (*x_axis, *y_axis))
    return (f'<camera name="{layout.CAMERA_NAME}" mode="fixed" pos="{pos}" xyaxes="{axes}" '
            f'fovy="{FOVY_DEG}"/>')


class Kinect:
    """Renders registered RGB-D frames from the model's ``layout.CAMERA_NAME`` camera.

    The OpenGL renderer is created on the first :meth:`render` and reused; call
    :meth:`close` to free it. ``camera`` is the calibrated model perception uses.
    ``posture``: (qpos addresses (n,), values (n,)) the frames draw the model in, e.g. an
    arm's observe posture (``likeme.world.arms.arm_spec``); the ``data`` rendered is
    never changed (None: drawn as it is).
    """

    def __init__(self, model: mujoco.MjModel, *, width: int = 640, height: int = 480,
                 noise: bool = True, table_radius: float = layout.TABLE_RADIUS,
                 posture: tuple[Sequence[int], Sequence[float]] | None = None) -> None:
        cam_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, layout.CAMERA_NAME)
        if cam_id < 0:
            names = [model.camera(i).name for i in range(model.ncam)]
            raise UnknownNameError("camera", layout.CAMERA_NAME, names, where="MJCF model")
        if width > model.vis.global_.offwidth or height > model.vis.global_.offheight:
            raise CameraError(f"Kinect: {width}x{height} exceeds the model's offscreen buffer "
                              f"{model.vis.global_.offwidth}x{model.vis.global_.offheight}; "
                              "set <visual><global offwidth=... offheight=.../>")
        self._model = model
        self._cam_id = cam_id
        self._width, self._height = int(width), int(height)
        self._noise = bool(noise)
        self._renderer: mujoco.Renderer | None = None
        self._posture = None if posture is None else (np.asarray(posture[0], dtype=int),
                                                      np.asarray(posture[1], dtype=float))
        self._drawn: mujoco.MjData | None = None  # the copy of data drawn in the posture
        self.camera = _calibrate(model, cam_id, self._width, self._height, table_radius)

    def render(self, data: mujoco.MjData, *, rng: np.random.Generator, time: float = 0.0,
               hide_groups: Iterable[int] = ()) -> Frame:
        """The current scene as a Frame: colour (H, W, 3) uint8 RGB, depth (H, W) uint16 [mm]
        along the optical axis, 0 = no reading. ``hide_groups``: geom groups not drawn."""
        renderer = self._get_renderer()
        data = self._in_posture(data)
        option = mujoco.MjvOption()
        option.geomgroup[:] = 1        # MuJoCo hides groups 3-5 by default; the hand is 3
        option.sitegroup[:] = 0        # markers are not things a camera sees
        for group in hide_groups:
            option.geomgroup[int(group)] = 0
        renderer.update_scene(data, camera=self._cam_id, scene_option=option)
        flags = renderer.scene.flags
        flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
        flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = False
        flags[mujoco.mjtRndFlag.mjRND_SKYBOX] = False
        color = renderer.render()
        renderer.enable_depth_rendering()
        try:
            depth_m = renderer.render()
        finally:
            renderer.disable_depth_rendering()
        far = self._model.vis.map.zfar * self._model.stat.extent
        depth_m[depth_m >= 0.999 * far] = 0.0
        if self._noise:
            color, depth_m = _add_noise(color, depth_m, rng)
        return Frame(color=color, depth=_to_millimetres(depth_m), time=float(time))

    def _in_posture(self, data: mujoco.MjData) -> mujoco.MjData:
        """``data``, or a copy of it with the posture's qpos, its poses computed."""
        if self._posture is None:
            return data
        if self._drawn is None:
            self._drawn = mujoco.MjData(self._model)
        mujoco.mj_copyData(self._drawn, self._model, data)
        adr, q = self._posture
        self._drawn.qpos[adr] = q
        mujoco.mj_kinematics(self._model, self._drawn)
        mujoco.mj_camlight(self._model, self._drawn)
        return self._drawn

    def close(self) -> None:
        """Free the renderer (a later render() makes a new one)."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def _get_renderer(self) -> mujoco.Renderer:
        if self._renderer is None:
            # No multisampling: a depth camera has none, and it costs 3x on software GL.
            quality = self._model.vis.quality
            samples, quality.offsamples = quality.offsamples, 0
            try:
                self._renderer = mujoco.Renderer(self._model, height=self._height,
                                                 width=self._width)
            finally:
                quality.offsamples = samples
        return self._renderer


def _calibrate(model: mujoco.MjModel, cam_id: int, width: int, height: int,
               table_radius: float) -> Camera:
    """Intrinsics from fovy (square pixels) and the OpenCV-axes pose in the table frame."""
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    mujoco.mj_camlight(model, data)
    rot_mj = data.cam_xmat[cam_id].reshape(3, 3)
    pose = np.eye(4)
    pose[:3, :3] = rot_mj @ np.diag([1.0, -1.0, -1.0])   # MuJoCo (x, y up, -z fwd) -> OpenCV
    pose[:3, 3] = data.cam_xpos[cam_id]
    focal = 0.5 * height / np.tan(np.radians(model.cam_fovy[cam_id]) / 2.0)
    return Camera(width=width, height=height, fx=float(focal), fy=float(focal),
                  cx=(width - 1) / 2.0, cy=(height - 1) / 2.0, camera_to_table=pose,
                  table_radius=table_radius, max_objects=3,
                  extra={"source": "likeme simulator", "fovy_deg": float(model.cam_fovy[cam_id])})


def _add_noise(color: np.ndarray, depth_m: np.ndarray,
               rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Kinect-like noise (module docstring); depth [m] float32, 0 = no reading, stays 0."""
    sigma = _SIGMA0 + _SIGMA2 * np.square(depth_m - _Z0)
    noisy = depth_m + sigma * rng.standard_normal(depth_m.shape, dtype=np.float32)
    jump_v = np.abs(np.diff(depth_m, axis=0)) > _EDGE_JUMP
    jump_h = np.abs(np.diff(depth_m, axis=1)) > _EDGE_JUMP
    edge = np.zeros(depth_m.shape, dtype=bool)
    edge[1:] |= jump_v
    edge[:-1] |= jump_v
    edge[:, 1:] |= jump_h
    edge[:, :-1] |= jump_h
    lost = rng.random(depth_m.shape, dtype=np.float32)
    noisy[(depth_m <= 0) | (lost < _DROPOUT) | (edge & (lost > 1.0 - _EDGE_DROP))] = 0.0
    shade = rng.integers(-_COLOR_NOISE, _COLOR_NOISE + 1, size=(*color.shape[:2], 1),
                         dtype=np.int16) + color
    return np.clip(shade, 0, 255).astype(np.uint8), noisy


def _to_millimetres(depth_m: np.ndarray) -> np.ndarray:
    """Depth [m] -> uint16 [mm]; outside DEPTH_RANGE -> 0 (no reading)."""
    out = np.rint(depth_m * np.float32(1000.0))
    out[(depth_m < DEPTH_RANGE[0]) | (depth_m > DEPTH_RANGE[1])] = 0
    return out.astype(np.uint16)
