"""Property tests: damaged frames never raise anything but the documented FrameError
(UnusableFrameError included), and whatever is reported is finite and a valid state."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from perception_scenes import OBJECTS

from likeme.base.errors import FrameError
from likeme.perception import Frame, detect, watch
from likeme.perception.synthetic import arm_towards, render
from likeme.spec import load_domain

STATES = load_domain(None).domain.states
SETTINGS = settings(max_examples=40, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])


@pytest.fixture(scope="module")
def good(camera):
    arm = arm_towards((0.1, 0.1, 0.08), from_angle=0.3, length=1.6)
    return render(camera, [*OBJECTS, arm], rng=np.random.default_rng(40), noise_mm=2.0)


rect = st.tuples(st.integers(0, 479), st.integers(0, 639), st.integers(1, 480),
                 st.integers(1, 640))
damage = st.one_of(
    st.tuples(st.just("fill"), rect, st.sampled_from([0, 1, 400, 1500, 65535])),
    st.tuples(st.just("salt"), st.floats(0.0, 1.0), st.integers(0, 2**31)),
    st.tuples(st.just("colour"), rect, st.integers(0, 255)),
    st.tuples(st.just("shape"), st.integers(-200, 200), st.integers(-200, 200)),
    st.tuples(st.just("dtype"), st.sampled_from(["float32", "float64", "int32", "uint8"]),
              st.booleans()),
    st.tuples(st.just("channels"), st.sampled_from([1, 2, 4])),
)


def _damage(frame: Frame, how) -> Frame:
    color, depth = frame.color.copy(), frame.depth.copy()
    kind = how[0]
    if kind == "fill":
        (r, c, h, w), value = how[1], how[2]
        depth[r:r + h, c:c + w] = value
    elif kind == "salt":
        rng = np.random.default_rng(how[2])
        hit = rng.random(depth.shape) < how[1]
        depth[hit] = rng.integers(0, 65536, hit.sum())
    elif kind == "colour":
        (r, c, h, w), value = how[1], how[2]
        color[r:r + h, c:c + w] = value
    elif kind == "shape":
        dh, dw = how[1], how[2]
        h, w = max(1, 480 + dh), max(1, 640 + dw)
        depth = np.resize(depth, (h, w))
        color = np.resize(color, (h, w, 3))
    elif kind == "dtype":
        depth = depth.astype(how[1])
        if how[2] and depth.dtype.kind == "f":
            depth[::7, ::5] = np.nan
    elif kind == "channels":
        n = how[1]
        color = color[..., 0] if n == 1 else np.concatenate([color, color], -1)[..., :n]
    return Frame(color=color, depth=depth)


def _check(dets):
    for d in dets:
        assert d.state in STATES
        assert all(math.isfinite(v) for v in (*d.centroid, d.angle, *d.size, d.height))
        assert -math.pi / 2 <= d.angle < math.pi / 2


@SETTINGS
@given(how=damage)
def test_damaged_frame_detect(camera, background, good, how):
    try:
        dets = detect(_damage(good, how), camera=camera, background=background)
    except FrameError:
        return
    _check(dets)
    assert len(dets) <= camera.max_objects


@SETTINGS
@given(hows=st.lists(damage, min_size=1, max_size=3))
def test_damaged_frames_in_a_sequence(camera, background, good, hows):
    frames = [good] + [_damage(good, h) for h in hows] + [good]
    w = watch(frames, camera=camera, background=background)
    assert w.frames_used + w.frames_skipped == len(frames)
    assert w.frames_used >= 2 and len(w.objects) <= camera.max_objects
    for o in w.objects:  # the scene did not change: nothing may be reported as moved
        assert o.initial in STATES and o.initial == o.final and o.motion == "none"
