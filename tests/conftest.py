"""Test-wide set-up: headless MuJoCo rendering, and one simulated tabletop to share.

MuJoCo picks its OpenGL back-end when it is first imported; a test module that imports
``mujoco`` before ``likeme.world`` would otherwise get GLFW, which has no display here.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import pytest  # noqa: E402


@pytest.fixture(scope="session")
def table():
    """One Tabletop for the tests that only reset and use it (every reset is seeded, so
    earlier tests do not change what later ones see). Tests that break a scene on
    purpose make their own."""
    from likeme.world import Tabletop

    t = Tabletop()
    yield t
    t.close()
