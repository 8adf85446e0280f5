"""Shared procedural scenes: a camera tilted over the table, its empty-table background and
three objects (a green pear, a yellow lemon and a skin-coloured brown chicken)."""

from __future__ import annotations

import numpy as np
import pytest

from likeme.perception import Background, look_at
from likeme.perception.synthetic import Ellipsoid, render

PEAR = Ellipsoid((0.05, 0.28, 0.03), (0.05, 0.03, 0.03), (120, 180, 60), yaw=0.5)
LEMON = Ellipsoid((-0.2, -0.25, 0.04), (0.04, 0.04, 0.04), (230, 210, 40))
CHICKEN = Ellipsoid((0.3, -0.1, 0.035), (0.06, 0.035, 0.035), (160, 100, 50), yaw=-1.0)
OBJECTS = (PEAR, LEMON, CHICKEN)


@pytest.fixture(scope="session")
def camera():
    return look_at((-0.5, 0.0, 1.5), (0.0, 0.0, 0.0), up=(1, 0, 0))


@pytest.fixture(scope="session")
def background_frame(camera):
    return render(camera, rng=np.random.default_rng(1), noise_mm=2.0, dropout=0.01)


@pytest.fixture(scope="session")
def background(background_frame):
    return Background.from_frames([background_frame])
