"""Known-answer RGB-D frames without a camera: a ray-cast table disc over a floor, with
ellipsoids standing for objects and for a forearm reaching in. For tests, benchmarks and
trying the pipeline; not a simulator (see likeme.world for that).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from likeme.perception.frames import Camera, Frame

__all__ = ["Ellipsoid", "Demonstrator", "render", "arm_towards", "hand_shapes", "demonstration",
           "SKIN_RGB", "GRASPS", "PUSHES"]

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
                radius: float = 0.045, color: tuple[int, int, int] = SKIN_RGB,
                rise: float = 0.0) -> Ellipsoid:
    """A forearm whose tip is at ``hand`` (x, y, z) [m] reaching in from the table edge at
    polar angle ``from_angle`` [rad], rising by ``rise`` [rad] towards the elbow; long
    enough to cross the edge of a 0.6 m table."""
    hx, hy, hz = hand
    d = np.array([np.cos(from_angle), np.sin(from_angle)])
    half = length / 2
    centre = np.array([hx, hy]) + d * (half * np.cos(rise))
    return Ellipsoid(centre=(float(centre[0]), float(centre[1]), float(hz + half * np.sin(rise))),
                     axes=(half, radius, radius), color=color,
                     yaw=float(from_angle), pitch=-float(rise))


@dataclass(frozen=True)
class Demonstrator:
    """How the scripted person moves: ``grasp`` "side" (hand beside the object), "top"
    (palm over it, hiding it from above) or "pinch" (fingertips on its top); ``push``
    "fingertips" or "flat" (the flat hand behind it); ``arm_from``: polar angle [rad] the
    arm comes from (None: from behind the grasp or push); ``skin`` and ``sleeve`` RGB
    (sleeve None: a bare forearm)."""

    grasp: str = "side"
    push: str = "fingertips"
    arm_from: float | None = None
    skin: tuple[int, int, int] = SKIN_RGB
    sleeve: tuple[int, int, int] | None = None


GRASPS = ("side", "top", "pinch")
PUSHES = ("fingertips", "flat")
_RISE = np.radians(15.0)   # [rad] the forearm rises towards the elbow
_WRIST = 0.09              # [m] bare skin from the hand's tip before the sleeve starts


def hand_shapes(tip: Sequence[float] | np.ndarray, *, towards: float, person: Demonstrator,
                palm: str) -> list[Ellipsoid]:
    """The hand at ``tip`` (x, y, z) [m] with the arm going out at polar angle ``towards``:
    ``palm`` "side" (a vertical hand), "top" (a flat palm, centred on ``tip``, over what it
    holds), "pinch" (fingertips), "flat" (a wide vertical palm)."""
    at = np.asarray(tip, float)
    d = np.array([np.cos(towards), np.sin(towards), 0.0])
    shapes = []
    if palm == "top":
        shapes.append(Ellipsoid(_xyz(at), (0.065, 0.05, 0.018), person.skin, yaw=towards))
        wrist = at + d * 0.06
    elif palm == "flat":
        shapes.append(Ellipsoid(_xyz(at + d * 0.012), (0.015, 0.06, 0.045), person.skin,
                                yaw=towards))
        wrist = at + d * 0.03
    elif palm == "pinch":
        shapes.append(Ellipsoid(_xyz(at + d * 0.03), (0.04, 0.018, 0.015), person.skin,
                                yaw=towards, pitch=-0.5))
        wrist = at + d * 0.06 + np.array([0, 0, 0.03])
    else:
        wrist = at
    if person.sleeve is None:
        shapes.append(arm_towards(wrist, from_angle=towards, length=1.6, rise=_RISE,
                                  color=person.skin))
    else:
        shapes.append(arm_towards(wrist, from_angle=towards, length=2 * _WRIST, rise=_RISE,
                                  color=person.skin))
        elbow = wrist + d * _WRIST * np.cos(_RISE) + np.array([0, 0, _WRIST * np.sin(_RISE)])
        shapes.append(arm_towards(elbow, from_angle=towards, length=1.6, radius=0.055,
                                  rise=_RISE, color=person.sleeve))
    return shapes


def _xyz(v: np.ndarray) -> tuple[float, float, float]:
    """``tuple(v)`` of a point (3,), typed as one."""
    return v[0], v[1], v[2]


def demonstration(camera: Camera, objects: Sequence[Ellipsoid], *, mover: int,
                  target: tuple[float, float], lifted: bool, rng: np.random.Generator,
                  lift: float = 0.1, steps: int = 10, floor_z: float = -0.75,
                  noise_mm: float = 2.0, dropout: float = 0.01,
                  person: Demonstrator = Demonstrator()) -> list[Frame]:
    """Frames of a scripted demonstration: ``objects[mover]`` goes to ``target`` (x, y) [m]
    ``lifted`` (held as ``person.grasp`` says, lifted by ``lift``) or not (slid, the hand
    behind it, as ``person.push`` says); a forearm reaches in past the table edge and
    leaves again. A target beyond the table radius ends on the floor; a mover that starts
    beyond it is carried in from the floor. 2 empty frames, 3 approaching, ``steps`` moving
    (+ 2 lifting and 2 lowering when lifted), 3 withdrawing, 2 empty."""
    obj = objects[mover]
    start = np.array(obj.centre[:2], float)
    goal = np.array(target, float)
    on_table = np.hypot(*start) <= camera.table_radius
    rest_z = obj.centre[2] if on_table else obj.axes[2]   # resting on the table top
    start_z = obj.centre[2]
    heading = (goal - start) / max(np.linalg.norm(goal - start), 1e-9)
    reach = max(obj.axes[:2])
    palm = person.grasp if lifted else person.push
    if not lifted:
        away = -heading
    else:
        side = np.array([-heading[1], heading[0]])
        away = side if side @ start >= 0 else -side      # the side nearer the edge
    if person.arm_from is not None:
        away = np.array([np.cos(person.arm_from), np.sin(person.arm_from)])
        if not lifted and away @ heading > -0.3:   # a push comes from behind
            away = -heading
    towards = float(np.arctan2(away[1], away[0]))
    if palm == "top":
        offset, hand_dz = np.zeros(2), obj.axes[2] + 0.018
    elif palm == "pinch":
        offset, hand_dz = away * 0.01, obj.axes[2] + 0.005
    elif palm == "flat":
        offset, hand_dz = away * (reach + 0.016), 0.0
    else:
        offset, hand_dz = away * (reach + 0.05), 0.0
    poses: list[tuple[np.ndarray, float, np.ndarray | None]] = []   # object xy, z, hand xyz
    far = start + away * 0.9
    for _ in range(2):
        poses.append((start, start_z, None))
    for a in np.linspace(0, 1, 4)[:3]:
        hand = far + (start + offset - far) * (a + 1 / 3)
        poses.append((start, start_z, np.array([*hand, start_z + hand_dz + 0.1 * (1 - a)])))
    up = lift if lifted else 0.0
    path: list[tuple[np.ndarray, float]] = []
    if lifted:
        path += [(start, start_z + (rest_z + up - start_z) * a) for a in (0.5, 1.0)]
    path += [(start + (goal - start) * a, rest_z + up) for a in np.linspace(0, 1, steps)]
    if lifted:
        path += [(goal, rest_z + up * a) for a in (0.5, 0.0)]
    for xy, z in path:
        poses.append((xy, z, np.array([*(xy + offset), z + hand_dz])))
    end_z = rest_z if np.hypot(*goal) <= camera.table_radius else floor_z + obj.axes[2]
    back = goal + away * 0.9
    for a in (1 / 3, 2 / 3, 1.0):
        hand = goal + offset + (back - goal - offset) * a
        poses.append((goal, end_z, np.array([*hand, rest_z + hand_dz + 0.02 + 0.1 * a])))
    for _ in range(2):
        poses.append((goal, end_z, None))
    frames = []
    for k, (xy, z, hand) in enumerate(poses):
        shapes = list(objects)
        shapes[mover] = replace(obj, centre=(float(xy[0]), float(xy[1]), float(z)))
        if hand is not None:
            shapes += hand_shapes(hand, towards=towards, person=person, palm=palm)
        frames.append(render(camera, shapes, floor_z=floor_z, rng=rng, noise_mm=noise_mm,
                             dropout=dropout, time=k / 15.0))
    return frames


def render(camera: Camera, shapes: Sequence[Ellipsoid] = (), *, floor_z: float = -0.75,
           rng: np.random.Generator | None = None, noise_mm: float = 0.0,
           dropout: float = 0.0, time: float = 0.0) -> Frame:
    """Ray-cast a frame: depth along the optical axis [mm] (+ N(0, noise_mm) and a
    ``dropout`` fraction of zero readings, from ``rng``), colour with simple shading."""
    rays, o, base_depth, base_color = _base(camera, floor_z)
    depth, color = base_depth.copy(), base_color.copy()
    for shape in shapes:
        win = _window(camera, shape)
        if win is None:
            continue
        r0, r1, c0, c1 = win
        s, shade = _hit(shape, o, rays[r0:r1, c0:c1])
        d, c = depth[r0:r1, c0:c1], color[r0:r1, c0:c1]
        nearer = s < d
        d[nearer] = s[nearer]
        c[nearer] = np.array(shape.color, np.float32) * shade[nearer][:, None]
    mm = depth * 1000.0
    if rng is not None and noise_mm > 0:
        mm = mm + rng.normal(0.0, noise_mm, mm.shape)
    mm = np.where(np.isfinite(mm) & (mm > 0) & (mm < 65535), np.round(mm), 0)
    if rng is not None and dropout > 0:
        mm[rng.random(mm.shape) < dropout] = 0
    return Frame(color=np.clip(np.round(color), 0, 255).astype(np.uint8),
                 depth=mm.astype(np.uint16), time=time)


_BASE: dict[tuple, tuple] = {}


def _base(camera: Camera, floor_z: float) -> tuple:
    """Cached per camera: rays (H, W, 3) in the table frame, origin, table + floor images."""
    pose = np.asarray(camera.camera_to_table, dtype=float)
    key = (camera.width, camera.height, camera.fx, camera.fy, camera.cx, camera.cy,
           pose.tobytes(), camera.table_radius, floor_z)
    if key in _BASE:
        return _BASE[key]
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
    _BASE.clear()
    _BASE[key] = (rays, o, depth, color)
    return _BASE[key]


def _window(camera: Camera, shape: Ellipsoid) -> tuple[int, int, int, int] | None:
    """The pixel window (rows r0:r1, cols c0:c1) holding the shape's bounding box."""
    r = max(shape.axes)
    cx, cy, cz = shape.centre
    corners = np.array([[cx + a * r, cy + b * r, cz + c * r] for a in (-1, 1)
                        for b in (-1, 1) for c in (-1, 1)])
    uv = camera.table_to_pixels(corners)
    if np.isnan(uv).any():
        return 0, camera.height, 0, camera.width
    c0, r0 = np.floor(uv.min(axis=0)).astype(int) - 1
    c1, r1 = np.ceil(uv.max(axis=0)).astype(int) + 2
    r0, c0 = max(r0, 0), max(c0, 0)
    r1, c1 = min(r1, camera.height), min(c1, camera.width)
    return (r0, r1, c0, c1) if r1 > r0 and c1 > c0 else None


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
