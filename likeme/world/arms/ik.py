"""Differential inverse kinematics (mink + daqp) for any declared arm."""

from __future__ import annotations

import mink
import numpy as np

from likeme.world.arms.arm_spec import Arm

__all__ = ["ArmIK"]

POSITION_COST = 1.0     # task weights of the grip frame: position [1/m] ...
ORIENTATION_COST = 0.3  # ... and orientation [1/rad] (a top-down hand matters less)
LM_DAMPING = 1e-3       # Levenberg-Marquardt damping of the frame task


class ArmIK:
    """Differential IK on a kinematic copy of ``arm`` alone (the default: the Gambit arm).

    ``solve(q, position, yaw)`` moves from joint angles ``q`` (n,) [rad] towards the
    top-down grip pose at ``position`` (3,) [m] with yaw ``yaw`` [rad]; it returns the new
    joint angles and the remaining position error [m]. Joint limits are enforced.
    """

    def __init__(self, arm: Arm | None = None, *, dt: float = 0.02,
                 iterations: int = 1) -> None:
        if arm is None:
            from likeme.world.arms.gambit import ARM

            arm = ARM
        self.arm: Arm = arm
        self.model = arm.alone()
        self.configuration = mink.Configuration(self.model)
        self.task = mink.FrameTask(arm.prefix + arm.grip_site, "site",
                                   position_cost=POSITION_COST,
                                   orientation_cost=ORIENTATION_COST, lm_damping=LM_DAMPING)
        self.limits = [mink.ConfigurationLimit(self.model)]
        self.dt = dt
        self.iterations = iterations
        self.qadr = np.array([self.model.joint(arm.prefix + j).qposadr[0] for j in arm.joints])
        self._site = self.model.site(arm.prefix + arm.grip_site).id

    def _full(self, q: np.ndarray) -> np.ndarray:
        full = np.zeros(self.model.nq)
        full[self.qadr] = q
        return full

    def solve(self, q: np.ndarray, position: np.ndarray, yaw: float, *,
              iterations: int | None = None) -> tuple[np.ndarray, float]:
        self.configuration.update(self._full(q))
        c, s = np.cos(yaw), np.sin(yaw)
        rot = mink.SO3.from_matrix(np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]))
        self.task.set_target(mink.SE3.from_rotation_and_translation(rot, np.asarray(position)))
        for _ in range(iterations or self.iterations):
            vel = mink.solve_ik(self.configuration, [self.task], self.dt, "daqp",
                                limits=self.limits)
            self.configuration.integrate_inplace(vel, self.dt)
        err = float(np.linalg.norm(self.configuration.data.site_xpos[self._site] - position))
        return self.configuration.q[self.qadr].copy(), err

    def grip_position(self, q: np.ndarray) -> np.ndarray:
        """Forward kinematics: the grip site position (3,) [m] for joint angles ``q`` (n,)."""
        self.configuration.update(self._full(q))
        return self.configuration.data.site_xpos[self._site].copy()

    def grip_yaw(self) -> float:
        """The yaw [rad] of the grip site in the last configuration solved or updated."""
        xmat = self.configuration.data.site_xmat[self._site]
        return float(np.arctan2(xmat[3], xmat[0]))
