"""Adapting a packaged arm model to the tabletop's conventions (``arm_spec``)."""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import mujoco
import numpy as np

__all__ = ["adapt_bodies", "add_grip_site", "GRIP_SITE"]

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
