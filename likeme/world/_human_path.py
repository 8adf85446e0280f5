"""The human demonstrator's scripted path: segments of hand motion, planned and played.

Private helper of ``likeme.world.human``. A plan is a list of ``Segment``: the hand moves
from ``start`` to ``end`` (minimum-jerk) in ``duration``, holding the object (it follows
the hand rigidly) or not; ``park`` puts the hand out of view. All lengths [m], times [s].
"""

from __future__ import annotations

from typing import NamedTuple

import mujoco
import numpy as np

from likeme.perception.frames import Frame
from likeme.world import layout
from likeme.world.camera import Kinect

__all__ = ["Segment", "plan_place", "plan_push", "play", "to_circle"]

_GAP = 0.008            # [m] palm to object surface (the fingertips touch it)
_ENTRY = 0.12           # [m] the hand enters this far beyond the table edge
_PINCH_DEPTH = 0.015    # [m] a pinch holds the object this far below its top
_FINGERTIP_Z = 0.012    # [m] fingertips push this high above the object's bottom
_HAND_SPEED, _CARRY_SPEED, _PUSH_SPEED = 0.9, 0.6, 0.45  # [m/s] average speeds


class Segment(NamedTuple):
    duration: float          # [s]
    start: np.ndarray        # (3,) hand position [m]
    end: np.ndarray          # (3,) hand position [m]
    yaw: float               # hand heading about z [rad]
    hold: bool = False       # the object follows the hand
    park: bool = False       # the hand is parked out of view


def plan_place(model: mujoco.MjModel, data: mujoco.MjData, bid: int, goal: np.ndarray, *,
               lift: float, grasp: str = "side", side: float = 0.0,
               table_radius: float = layout.TABLE_RADIUS) -> list[Segment]:
    """Reach in from the table side at polar angle ``side`` [rad], grasp (``grasp``: "side"
    the palm against the object's near side, "pinch" the fingertips at its top, "top" the
    palm flat on its top), lift ``lift`` clear, carry to ``goal`` (x, y), put down (the
    landing surface is found by a ray, wherever the goal is)."""
    heading = -np.array([np.cos(side), np.sin(side)])
    yaw = float(np.arctan2(heading[1], heading[0]))
    com, corners = data.xpos[bid].copy(), _corners(model, data, bid)
    bottom, top = corners[:, 2].min(), corners[:, 2].max()
    if grasp == "top":
        contact = _point(com[:2], top + 0.002)
    else:
        grasp_z = bottom + np.clip(0.5 * (top - bottom), 0.025, 0.06)
        if grasp == "pinch":
            grasp_z = max(grasp_z, top - _PINCH_DEPTH)
        contact = _point(com[:2] - (_support(corners, com, -heading) + _GAP) * heading, grasp_z)
    offset = com - contact
    up = np.array([0.0, 0.0, lift + 0.01 - bottom])
    drop_xy = goal - offset[:2]
    surface = _surface_z(model, data, goal)
    down = _point(drop_xy, surface + (contact[2] - bottom) + 0.003)
    above = _point(drop_xy, contact[2] + up[2])
    segments = _enter(contact, heading, yaw, table_radius)
    segments += [Segment(0.15, contact, contact, yaw, hold=True),
                 Segment(0.4, contact, contact + up, yaw, hold=True),
                 _move(contact + up, above, yaw, _CARRY_SPEED, hold=True),
                 _move(above, down, yaw, 0.5 * _CARRY_SPEED, hold=True, least=0.3),
                 Segment(0.1, down, down, yaw)]
    return segments + _leave(down, heading, yaw, table_radius)


def plan_push(model: mujoco.MjModel, data: mujoco.MjData, bid: int, goal: np.ndarray, *,
              off_table: bool, low: bool = False,
              table_radius: float = layout.TABLE_RADIUS) -> list[Segment]:
    """Put the palm behind the object on the line to ``goal`` and slide it there (or, for
    ``off_table``, until it is wholly beyond the edge and falls); ``low``: with the
    fingertips, just above the table."""
    com, corners = data.xpos[bid].copy(), _corners(model, data, bid)
    line = goal - com[:2]
    heading = line / max(np.linalg.norm(line), 1e-9)
    yaw = float(np.arctan2(heading[1], heading[0]))
    bottom, top = corners[:, 2].min(), corners[:, 2].max()
    push_z = bottom + np.clip(0.35 * (top - bottom), 0.02, 0.04)  # palm below the top
    if low:
        push_z = bottom + _FINGERTIP_Z
    contact = _point(com[:2] - (_support(corners, com, -heading) + _GAP) * heading, push_z)
    if off_table:
        reach = np.max(np.linalg.norm(corners[:, :2] - com[:2], axis=1))
        travel = to_circle(com[:2], heading, table_radius + reach + 0.02)
    else:
        travel = float(np.linalg.norm(line))
    end = contact + np.append(travel * heading, 0.0)
    segments = _enter(contact, heading, yaw, table_radius)
    segments += [_move(contact, end, yaw, _PUSH_SPEED, hold=True, least=0.4),
                 Segment(0.15, end, end, yaw)]
    return segments + _leave(end, heading, yaw, table_radius)


def play(model: mujoco.MjModel, data: mujoco.MjData, segments: list[Segment], *, bid: int,
         joint: int, mocap: int, kinect: Kinect, rng: np.random.Generator, fps: float,
         trace: list | None) -> list[Frame]:
    """Step physics through the plan, rendering a frame every 1/fps of simulated time."""
    qadr, vadr = model.jnt_qposadr[joint], model.jnt_dofadr[joint]
    dt = model.opt.timestep
    frames: list[Frame] = []

    def shoot(step: int) -> None:
        mujoco.mj_forward(model, data)
        frames.append(kinect.render(data, rng=rng, time=step * dt))
        if trace is not None:
            corners = _corners(model, data, bid)
            trace.append((step * dt, (*data.xpos[bid, :2], float(corners[:, 2].min()))))

    _place_hand(data, mocap, np.asarray(layout.HAND_PARK, dtype=float), 0.0)
    shoot(0)
    step, offset, quat = 0, None, data.qpos[qadr + 3:qadr + 7].copy()
    for seg in segments:
        n = max(1, round(seg.duration / dt))
        if seg.hold and offset is None:
            offset = data.qpos[qadr:qadr + 3] - seg.start
            quat = data.qpos[qadr + 3:qadr + 7].copy()
        elif not seg.hold:
            offset = None
        for i in range(1, n + 1):
            s, ds = _min_jerk(i / n)
            pos = seg.start + s * (seg.end - seg.start)
            _place_hand(data, mocap, np.asarray(layout.HAND_PARK) if seg.park else pos, seg.yaw)
            if offset is not None:
                data.qpos[qadr:qadr + 3] = pos + offset
                data.qpos[qadr + 3:qadr + 7] = quat
                data.qvel[vadr:vadr + 3] = ds / seg.duration * (seg.end - seg.start)
                data.qvel[vadr + 3:vadr + 6] = 0.0
            mujoco.mj_step(model, data)
            step += 1
            if step * dt >= len(frames) / fps - 0.5 * dt:   # frame k at the step nearest k/fps
                shoot(step)
    if frames[-1].time < step * dt - 0.5 * dt:
        shoot(step)
    return frames


def _enter(contact: np.ndarray, heading: np.ndarray, yaw: float,
           table_radius: float) -> list[Segment]:
    """Appear beyond the table edge behind the contact point, come in, touch."""
    back = to_circle(contact[:2], -heading, table_radius + _ENTRY)
    entry = _point(contact[:2] - back * heading, contact[2] + 0.15)
    near = _point(contact[:2] - 0.06 * heading, contact[2])
    return [_move(entry, near, yaw, _HAND_SPEED, least=0.3), Segment(0.2, near, contact, yaw)]


def _leave(pos: np.ndarray, heading: np.ndarray, yaw: float,
           table_radius: float) -> list[Segment]:
    """Back off, rise, go radially out beyond the edge, park; let the scene settle."""
    off = _point(pos[:2] - 0.06 * heading, max(pos[2], 0.0) + 0.06)
    radius = np.hypot(*off[:2])
    out_xy = off[:2] * max(1.0, (table_radius + _ENTRY) / max(radius, 1e-6))
    out = _point(out_xy, off[2] + 0.15)
    return [Segment(0.2, pos, off, yaw), _move(off, out, yaw, _HAND_SPEED, least=0.25),
            Segment(0.35, out, out, yaw, park=True)]


def _move(start: np.ndarray, end: np.ndarray, yaw: float, speed: float, *, hold: bool = False,
          least: float = 0.2) -> Segment:
    duration = max(least, float(np.linalg.norm(end - start)) / speed)
    return Segment(duration, start, end, yaw, hold=hold)


def _min_jerk(tau: float) -> tuple[float, float]:
    """Position share s(tau) and ds/dtau of a minimum-jerk profile, tau in [0, 1]."""
    return (10 * tau**3 - 15 * tau**4 + 6 * tau**5, 30 * tau**2 - 60 * tau**3 + 30 * tau**4)


def to_circle(xy: np.ndarray, direction: np.ndarray, radius: float) -> float:
    """Distance s >= 0 along ``direction`` (unit) from ``xy`` to the circle of ``radius``."""
    b = float(xy @ direction)
    c = float(xy @ xy) - radius**2
    return max(0.0, -b + np.sqrt(max(b * b - c, 0.0)))


def _point(xy: np.ndarray, z: float) -> np.ndarray:
    return np.array([xy[0], xy[1], z], dtype=float)


def _place_hand(data: mujoco.MjData, mocap: int, pos: np.ndarray, yaw: float) -> None:
    data.mocap_pos[mocap] = pos
    data.mocap_quat[mocap] = (np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2))


def _corners(model: mujoco.MjModel, data: mujoco.MjData, bid: int) -> np.ndarray:
    """(8 * n_geoms, 3) world corners of the bounding boxes of the body's geoms [m]."""
    signs = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], dtype=float)
    out = []
    for g in np.flatnonzero(_in_subtree(model, model.geom_bodyid, bid)):
        centre, half = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
        local = centre + signs * half
        out.append(data.geom_xpos[g] + local @ data.geom_xmat[g].reshape(3, 3).T)
    return np.concatenate(out)


def _in_subtree(model: mujoco.MjModel, bodies: np.ndarray, root: int) -> np.ndarray:
    inside = np.zeros(model.nbody, dtype=bool)
    for b in range(model.nbody):
        a = b
        while a > 0 and a != root:
            a = model.body_parentid[a]
        inside[b] = a == root
    return inside[bodies]


def _support(corners: np.ndarray, com: np.ndarray, direction: np.ndarray) -> float:
    """How far the object reaches from its centre along horizontal ``direction`` [m]."""
    return float(np.max((corners[:, :2] - com[:2]) @ direction))


def _surface_z(model: mujoco.MjModel, data: mujoco.MjData, xy: np.ndarray) -> float:
    """Height of the static surface (table, shelf or floor) under ``xy`` [m]."""
    groups = np.zeros(6, dtype=np.uint8)
    groups[layout.GROUP_STATIC] = 1
    geom = np.zeros(1, dtype=np.int32)
    top = 2.0
    dist = mujoco.mj_ray(model, data, _point(xy, top), np.array([0.0, 0.0, -1.0]), groups, 1, -1,
                         geom)
    return top - dist if dist >= 0 else layout.FLOOR_Z
