"""Test-wide set-up: headless MuJoCo rendering.

MuJoCo picks its OpenGL back-end when it is first imported; a test module that imports
``mujoco`` before ``likeme.world`` would otherwise get GLFW, which has no display here.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
