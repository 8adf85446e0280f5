"""Adapting a packaged arm model to the tabletop's conventions (``arm_spec``)."""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import mujoco
import numpy as np

__all__ = ["adapt_bodies", "add_grip_site", "servo", "GRIP_SITE"]

GRIP_SITE = "grip"  # the common grip site's name in every packaged arm
SITE_GROUP = 5      # sites the camera never draws (likeme.world.camera hides them all)


def _colliding(geom: mujoco.MjsGeom) -> bool:
    return bool(geom.contype or geom.conaffinity)


def adapt_bodies(spec: mujoco.MjSpec, *, touching: Iterable[str], group: int,
                 hide_collision: bool) -> None:
    """Gravity-compensate every body; put every geom in the arm's ``group``; only the
    bodies ``touching`` (the hand and the fingers) keep their collision geoms, which are
    made invisible with ``hide_collision`` (a visual mesh draws them)."""
    touching = set(touching)
    for body in spec.bodies:
        if body is spec.worldbody:
            continue
        body.gravcomp = 1.0
        for geom in body.geoms:
            geom.group = group
            if not _colliding(geom):
                continue
            if body.name not in touching:
                geom.contype, geom.conaffinity = 0, 0
            elif hide_collision:
                geom.rgba = [0.0, 0.0, 0.0, 0.0]


def add_grip_site(body: mujoco.MjsBody, *, pos: Sequence[float], x: Sequence[float],
                  z: Sequence[float]) -> None:
    """A site ``GRIP_SITE`` at ``pos`` in ``body`` whose x axis is ``x`` (the closing
    axis) and z axis ``z`` (away from the fingers), both in the body's frame."""
    ax, az = np.asarray(x, dtype=float), np.asarray(z, dtype=float)
    ax, az = ax / np.linalg.norm(ax), az / np.linalg.norm(az)
    mat = np.column_stack([ax, np.cross(az, ax), az])
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, mat.flatten())
    body.add_site(name=GRIP_SITE, pos=list(pos), quat=list(quat), size=[0.005] * 3,
                  group=SITE_GROUP)


def servo(spec: mujoco.MjSpec, *, joints: Iterable[str], kp: Sequence[float],
          damping: float, armature: float, dampratio: float = 1.0) -> None:
    """Position servos on ``joints`` (each its own actuator, added if it has none) with
    stiffness ``kp`` [N m/rad] and critical damping (``dampratio``); the joints' passive
    ``damping`` [N m s/rad] and ``armature`` [kg m^2] replace the package's (a servo
    that tracks its targets, as a lab's position controller does)."""
    by_joint = {a.target: a for a in spec.actuators}
    for name, gain in zip(joints, kp, strict=True):
        joint = spec.joint(name)
        joint.damping = [damping, *joint.damping[1:]]
        joint.armature = armature
        act = by_joint.get(name)
        if act is None:
            act = spec.add_actuator(name=name, target=name,
                                    trntype=mujoco.mjtTrn.mjTRN_JOINT)
            if joint.limited:
                act.ctrlrange = list(joint.range)
        act.set_to_position(kp=float(gain), dampratio=dampratio)
