"""World tests render headless: choose MuJoCo's OpenGL back-end before anything imports it."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
