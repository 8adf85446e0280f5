"""The body: a MuJoCo tabletop standing in for the paper's Gambit arm, Kinect and human.

Headless rendering needs an OpenGL back-end chosen before MuJoCo is imported; we
default ``MUJOCO_GL`` to ``egl`` (set it yourself, e.g. to ``glfw`` or ``osmesa``,
to override). It is the only environment variable likeme sets.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from likeme.base.extras import require  # noqa: E402

for _module in ("mujoco", "mink", "daqp"):
    require(_module, extra="sim", what="the simulated tabletop (likeme.world)")

from likeme.world.tabletop import Tabletop  # noqa: E402

__all__ = ["Tabletop"]
