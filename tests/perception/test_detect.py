"""Single frames with known answers: centroids, heights, angles, states, hands removed."""

from __future__ import annotations

import math

import numpy as np
import pytest
from perception_scenes import CHICKEN, LEMON, OBJECTS, PEAR

from likeme.base.errors import FrameError
from likeme.perception import Background, Frame, SkinModel, UnusableFrameError, detect
from likeme.perception.state import rotated_box
from likeme.perception.synthetic import SKIN_RGB, Ellipsoid, arm_towards, render


def _match(dets, shape):
    return min(dets, key=lambda d: math.dist(d.centroid, shape.centre[:2]))


def _angle_error(a, b):
    return abs((a - b + math.pi / 2) % math.pi - math.pi / 2)


def test_three_objects_centroids_heights_states(camera, background):
    frame = render(camera, OBJECTS, rng=np.random.default_rng(2), noise_mm=2.0, dropout=0.02)
    dets = detect(frame, camera=camera, background=background)
    assert len(dets) == 3
    for shape, state in ((PEAR, "left"), (LEMON, "right"), (CHICKEN, "right")):
        d = _match(dets, shape)
        assert math.dist(d.centroid, shape.centre[:2]) < 0.01
        assert abs(d.height - (shape.centre[2] + shape.axes[2])) < 0.01
        assert d.state == state
        assert -math.pi / 2 <= d.angle < math.pi / 2
    for shape in (PEAR, CHICKEN):  # elongated: the grasp axis is right
        assert _angle_error(_match(dets, shape).angle, shape.yaw) < math.radians(8)


def test_arm_from_the_edge_is_never_an_object(camera, background):
    rng = np.random.default_rng(3)
    for k, angle in enumerate(np.linspace(0, 2 * np.pi, 6, endpoint=False)):
        tip = (0.15 * math.cos(angle + 1), 0.15 * math.sin(angle + 1), 0.05 + 0.02 * k)
        arm = arm_towards(tip, from_angle=angle, length=1.6)
        assert detect(render(camera, [arm], rng=rng, noise_mm=2.0), camera=camera,
                      background=background) == []


def test_skin_coloured_object_on_the_table_is_kept(camera, background):
    blob = Ellipsoid((0.0, 0.2, 0.03), (0.05, 0.05, 0.03), SKIN_RGB)
    dets = detect(render(camera, [blob]), camera=camera, background=background)
    assert len(dets) == 1 and dets[0].state == "left"


def test_depth_holes_and_region_rule(camera, background):
    rng = np.random.default_rng(4)
    salt = render(camera, [LEMON], rng=rng, noise_mm=2.0, dropout=0.2)  # 20 % dropouts
    d = detect(salt, camera=camera, background=background)[0]
    assert math.dist(d.centroid, LEMON.centre[:2]) < 0.01
    frame = render(camera, [LEMON], rng=rng, noise_mm=2.0, dropout=0.02)
    depth = frame.depth.copy()
    u, v = (int(c) for c in d.pixel_centroid)
    depth[v - 3:v + 3, :] = 0  # a stripe of no readings across the lemon
    d2 = detect(Frame(frame.color, depth), camera=camera, background=background)[0]
    assert math.dist(d2.centroid, LEMON.centre[:2]) < 0.01


def test_object_on_the_floor_is_off_table(camera, background):
    on_floor = Ellipsoid((0.0, 0.95, -0.71), (0.05, 0.05, 0.04), (120, 180, 60))
    dets = detect(render(camera, [on_floor, LEMON]), camera=camera, background=background)
    states = sorted(d.state for d in dets)
    assert states == ["off_table", "right"]
    floor = next(d for d in dets if d.state == "off_table")
    assert math.dist(floor.centroid, (0.0, 0.95)) < 0.02


def test_max_objects_keeps_the_largest(camera, background):
    small = Ellipsoid((0.0, -0.4, 0.02), (0.03, 0.03, 0.02), (120, 180, 60))
    frame = render(camera, [*OBJECTS, small])
    assert len(detect(frame, camera=camera, background=background)) == camera.max_objects


def test_unusable_and_malformed_frames(camera, background):
    frame = render(camera, [LEMON])
    empty = Frame(frame.color, np.zeros_like(frame.depth))
    with pytest.raises(UnusableFrameError, match="unusable"):
        detect(empty, camera=camera, background=background)
    nan = frame.depth.astype(np.float32)
    nan[0, 0] = np.nan
    with pytest.raises(FrameError, match="NaN"):
        detect(Frame(frame.color, nan), camera=camera, background=background)
    with pytest.raises(FrameError, match="camera says 640x480"):
        big = np.zeros((960, 1280), np.uint16)
        detect(Frame(np.zeros((960, 1280, 3), np.uint8), big), camera=camera,
               background=background)
    with pytest.raises(FrameError, match="color"):
        detect(Frame(frame.color[..., 0], frame.depth), camera=camera, background=background)


def test_background_median_ignores_zero_readings(camera):
    rng = np.random.default_rng(5)
    frames = [render(camera, rng=rng, noise_mm=2.0, dropout=0.3) for _ in range(3)]
    bg = Background.from_frames(frames)
    truth = render(camera).depth.astype(float)
    valid = truth > 0
    assert np.all(bg.depth_mm[valid] > 0)  # every hole filled by another frame or a neighbour
    assert np.median(np.abs(bg.depth_mm[valid] - truth[valid])) < 3.0
    with pytest.raises(FrameError, match="no readings"):
        Background.from_frames([Frame(frames[0].color, np.zeros_like(frames[0].depth))])


def test_foreground_needs_more_than_the_tolerance():
    bg = Background.from_frames([Frame(np.zeros((2, 3, 3), np.uint8),
                                       np.array([[1000, 1000, 0], [1000, 1000, 1000]],
                                                np.uint16))])
    depth = np.array([[985, 984, 500], [0, 1200, 900]], np.uint16)
    fg = bg.foreground(depth)
    assert fg.tolist() == [[False, True, True], [False, False, True]]


def test_skin_model_default_fit_and_wrap():
    skin = SkinModel.default()
    px = np.array([SKIN_RGB, (230, 120, 140), (118, 128, 150), (120, 180, 60), (230, 210, 40),
                   (30, 20, 20)], np.uint8)
    assert skin.classify(px).tolist() == [True, True, False, False, False, False]
    rng = np.random.default_rng(6)
    samples = np.clip(rng.normal((60, 130, 200), 6, (500, 3)), 0, 255).astype(np.uint8)
    fitted = SkinModel.fit(samples)  # a blue "glove": far from the default hue
    assert fitted.classify(samples).mean() > 0.9
    assert not fitted.classify(np.array([SKIN_RGB], np.uint8))[0]
    assert SkinModel.from_json(fitted.to_json()) == fitted


@pytest.mark.parametrize("angle", np.linspace(-math.pi, math.pi, 13))
def test_rotated_box_angle_is_normalised(angle):
    rng = np.random.default_rng(7)
    local = rng.uniform((-0.06, -0.02), (0.06, 0.02), (400, 2))
    c, s = math.cos(angle), math.sin(angle)
    pts = local @ np.array([[c, s], [-s, c]]) + (0.1, -0.2)
    centre, (length, width), a = rotated_box(pts)
    assert -math.pi / 2 <= a < math.pi / 2
    assert _angle_error(a, angle) < math.radians(3)
    assert length > width and abs(length - 0.12) < 0.01 and math.dist(centre, (0.1, -0.2)) < 0.01
