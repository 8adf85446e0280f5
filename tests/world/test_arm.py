"""The arm reaches a grid over both regions pointing down, within its joint limits."""

import numpy as np
import pytest

from likeme.world import layout
from likeme.world.arms import gambit as arm
from likeme.world.arms.ik import ArmIK

GRID = [(x, y) for x in np.linspace(-0.45, 0.45, 7) for y in np.linspace(-0.5, 0.5, 9)
        if np.hypot(x, y) <= 0.55 and abs(y) >= 0.05]


@pytest.fixture(scope="module")
def ik():
    return ArmIK()


@pytest.mark.parametrize("z", [0.015, 0.2])
def test_reaches_grid_pointing_down(ik, z):
    low, high = ik.model.jnt_range[:6].T
    for x, y in GRID:
        target = np.array([x, y, z])
        yaw = 0.7
        q = arm.READY.copy()
        q[0] = np.arctan2(y - layout.ARM_BASE[1], x - layout.ARM_BASE[0])
        for _ in range(80):
            q, err = ik.solve(q, target, yaw)
            if err < 5e-4:
                break
        assert err < 1e-3, (x, y, z, err)
        assert np.all(q >= low - 1e-6) and np.all(q <= high + 1e-6)
        rot = ik.configuration.data.site_xmat[ik.model.site(arm.GRIP_SITE).id].reshape(3, 3)
        assert rot[2, 2] > 0.999, "gripper not pointing down"
        assert np.arctan2(rot[1, 0], rot[0, 0]) == pytest.approx(yaw, abs=0.02)


def test_far_point_off_the_table_is_out_of_reach(ik):
    q = arm.READY.copy()
    for _ in range(80):
        q, err = ik.solve(q, np.array([1.2, 0.9, 0.0]), 0.0)
    assert err > 0.1


def test_forward_kinematics_of_home_is_clear_of_the_regions(ik):
    p = ik.grip_position(arm.HOME)
    assert p[0] < -0.4 and p[2] > 0.2
