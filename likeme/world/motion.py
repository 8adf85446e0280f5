"""Joint and Cartesian motion of the arm in the running simulation, with fault detection.

``Driver`` steps MuJoCo (no rendering) while it moves the position-actuator targets:
joint-space moves interpolate the targets with a smoothstep; Cartesian line moves solve
inverse kinematics (``arms.ik.ArmIK``) every ``IK_PERIOD`` physics steps and ramp the targets
linearly in between. Every tick it checks for divergence (NaN, speed blow-up, MuJoCo
warnings) and raises ``Unstable``.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import mujoco
import numpy as np

from likeme.world.arms.ik import ArmIK

__all__ = ["Driver", "Unstable", "IKFailed", "IK_PERIOD", "MAX_SPEED"]

IK_PERIOD = 20        # physics steps per IK solve (2 ms steps: 25 Hz)
MAX_SPEED = 300.0     # [m/s or rad/s] any generalised velocity above this is divergence
WORLD_BOX = 4.0       # [m] a body farther than this from the table centre was thrown off
IK_TOLERANCE = 0.012  # [m] grip position error above which a target is unreachable
_WARNINGS = (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQPOS,
             mujoco.mjtWarning.mjWARN_BADQVEL, mujoco.mjtWarning.mjWARN_CONTACTFULL,
             mujoco.mjtWarning.mjWARN_CNSTRFULL)


class Unstable(Exception):
    """The simulation diverged."""


class IKFailed(Exception):
    """No joint angles reach the requested grip pose."""


def _actuator(model: mujoco.MjModel, joint: str) -> int:
    """The id of the (first) actuator that drives ``joint``."""
    jid = model.joint(joint).id
    return int(np.flatnonzero((model.actuator_trntype == mujoco.mjtTrn.mjTRN_JOINT)
                              & (model.actuator_trnid[:, 0] == jid))[0])


class Driver:
    """Moves the arm (``ik.arm``) of ``model``/``data``; ``ik_seconds`` accumulates wall
    time in IK."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, ik: ArmIK) -> None:
        self.model, self.data, self.ik = model, data, ik
        self.arm = arm = ik.arm
        self.qadr = np.array([model.joint(arm.prefix + j).qposadr[0] for j in arm.joints])
        self.act = np.array([_actuator(model, arm.prefix + j) for j in arm.joints])
        self.fingers = np.array([model.actuator(arm.prefix + f).id for f in arm.fingers])
        self._site = model.site(arm.prefix + arm.grip_site).id
        self.q_ref = arm.home_q
        self.ik_seconds = 0.0

    # ---- low level ---------------------------------------------------------------------
    def check(self) -> None:
        d = self.data
        if not (np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel))):
            raise Unstable("NaN in the state")
        if np.max(np.abs(d.qvel)) > MAX_SPEED:
            raise Unstable("speed blow-up")
        if np.max(np.abs(d.xpos)) > WORLD_BOX:
            raise Unstable("a body was thrown out of the scene")
        if any(d.warning[w].number for w in _WARNINGS):
            raise Unstable("MuJoCo warning")

    def step(self, n: int, *, start: np.ndarray | None = None,
             end: np.ndarray | None = None) -> None:
        """Step ``n`` times, ramping the joint targets from ``start`` to ``end`` if given."""
        for i in range(n):
            if start is not None:
                self.data.ctrl[self.act] = start + (end - start) * ((i + 1) / n)
            mujoco.mj_step(self.model, self.data)
        self.check()

    def wait(self, seconds: float) -> None:
        n = max(1, round(seconds / self.model.opt.timestep))
        while n > 0:
            k = min(n, IK_PERIOD)
            self.step(k)
            n -= k

    def gripper(self, width: float) -> None:
        """Set the finger targets for an opening ``width`` [m] (0 = closed)."""
        self.data.ctrl[self.fingers] = self.arm.finger_targets(width)

    def grip_position(self) -> np.ndarray:
        return self.data.site_xpos[self._site].copy()

    # ---- moves -------------------------------------------------------------------------
    def solve(self, position: np.ndarray, yaw: float) -> np.ndarray:
        """Joint angles for a top-down grip at ``position`` [m] with ``yaw`` [rad], solved
        from the IK seed posture; raises ``IKFailed``."""
        t = time.perf_counter()
        q = self.arm.seed(position)
        err = np.inf
        for _ in range(60):
            q, err = self.ik.solve(q, position, yaw)
            if err < 1e-3:
                break
        self.ik_seconds += time.perf_counter() - t
        if err > IK_TOLERANCE:
            raise IKFailed(f"cannot reach {position}")
        return q

    def move_joints(self, q: np.ndarray, seconds: float) -> None:
        """Joint-space move of the targets to ``q`` (n,) [rad], smoothstep in time."""
        q0 = self.q_ref.copy()
        ticks = max(1, round(seconds / (self.model.opt.timestep * IK_PERIOD)))
        prev = q0
        for k in range(1, ticks + 1):
            s = k / ticks
            nxt = q0 + (q - q0) * (3 * s * s - 2 * s * s * s)
            self.step(IK_PERIOD, start=prev, end=nxt)
            prev = nxt
        self.q_ref = np.array(q, dtype=float)

    def move_line(self, target: np.ndarray, yaw: float, speed: float, *,
                  stop: Callable[[], bool] | None = None) -> bool:
        """Move the grip in a straight line to ``target`` (3,) [m] at ``speed`` [m/s],
        keeping ``yaw``. Returns True if ``stop()`` ended it early; raises ``IKFailed``."""
        start = self.ik.grip_position(self.q_ref)
        dist = float(np.linalg.norm(target - start))
        dt = self.model.opt.timestep * IK_PERIOD
        ticks = max(1, int(np.ceil(dist / (speed * dt))))
        for k in range(1, ticks + 1):
            point = start + (target - start) * (k / ticks)
            t = time.perf_counter()
            q, err = self.ik.solve(self.q_ref, point, yaw)
            self.ik_seconds += time.perf_counter() - t
            if err > IK_TOLERANCE:
                raise IKFailed(f"cannot follow the line to {target}")
            self.step(IK_PERIOD, start=self.q_ref, end=q)
            self.q_ref = q
            if stop is not None and stop():
                return True
        return False
