"""Fixtures of the perception tests: a camera tilted over the table and its empty-table
background (scene parts in perception_scenes.py)."""

from __future__ import annotations

import numpy as np
import pytest

from likeme.perception import Background, look_at
from likeme.perception.synthetic import render


@pytest.fixture(scope="session")
def camera():
    return look_at((-0.5, 0.0, 1.5), (0.0, 0.0, 0.0), up=(1, 0, 0))


@pytest.fixture(scope="session")
def background_frame(camera):
    return render(camera, rng=np.random.default_rng(1), noise_mm=2.0, dropout=0.01)


@pytest.fixture(scope="session")
def background(background_frame):
    return Background.from_frames([background_frame])
