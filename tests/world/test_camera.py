"""The simulated Kinect: calibration, depth, noise, groups; on a minimal scene and the Tabletop."""
# ruff: noqa: E402  (MUJOCO_GL must be chosen before mujoco is imported)

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import cv2
import mujoco
import numpy as np
import pytest

from likeme.base.errors import UnknownNameError
from likeme.perception.frames import Camera
from likeme.world import layout
from likeme.world.camera import FOVY_DEG, Kinect, kinect_mjcf
from likeme.world.human import hand_mjcf

BOX_XY, BOX_HALF = (0.10, -0.25), (0.04, 0.03, 0.04)


def _scene(*, floor: bool = True, camera: bool = True) -> mujoco.MjModel:
    r, h = layout.TABLE_RADIUS, layout.TABLE_HEIGHT
    floor_xml = f'<geom type="plane" size="3 3 0.1" pos="0 0 {-h}" rgba="0.4 0.4 0.4 1"/>'
    half = " ".join(map(str, BOX_HALF))
    return mujoco.MjModel.from_xml_string(f"""<mujoco><visual><global offwidth="640"
offheight="480"/></visual><worldbody><light pos="0 0 3" dir="0 0 -1" directional="true"/>
{floor_xml if floor else ''}
<geom type="cylinder" size="{r} 0.02" pos="0 0 -0.02" rgba="0.7 0.7 0.7 1"/>
<body name="box" pos="{BOX_XY[0]} {BOX_XY[1]} {BOX_HALF[2]}"><freejoint/>
<geom type="box" size="{half}" rgba="0.2 0.6 0.2 1" group="{layout.GROUP_OBJECTS}"/></body>
{kinect_mjcf() if camera else ''}{hand_mjcf()}</worldbody></mujoco>""")


def _skin(color: np.ndarray) -> np.ndarray:
    hsv = cv2.cvtColor(color, cv2.COLOR_RGB2HSV).astype(int)
    h, s, v = hsv[..., 0], hsv[..., 1], hsv[..., 2]
    return ((h <= 20) | (h >= 160)) & (s > 50) & (v > 50)


@pytest.fixture(scope="module")
def scene():
    model = _scene()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    clean, noisy = Kinect(model, noise=False), Kinect(model)
    yield model, data, clean, noisy
    clean.close()
    noisy.close()


def test_camera_is_kinect_like_and_sees_the_whole_table(scene):
    _, _, kinect, _ = scene
    cam = kinect.camera
    assert (cam.width, cam.height) == (640, 480)
    assert cam.fx == cam.fy == pytest.approx(240.0 / np.tan(np.radians(FOVY_DEG / 2)))
    assert (cam.cx, cam.cy) == (319.5, 239.5)
    pose = cam.camera_to_table
    assert 1.4 <= pose[2, 3] <= 1.8
    assert pose[:3, 2] @ [0, 0, -1] > np.cos(np.radians(15))       # looks down
    angle = np.linspace(0, 2 * np.pi, 360)
    rim = np.stack([layout.TABLE_RADIUS * np.cos(angle), layout.TABLE_RADIUS * np.sin(angle),
                    0 * angle], axis=1)
    cam_pts = (rim - pose[:3, 3]) @ pose[:3, :3]
    u = cam.fx * cam_pts[:, 0] / cam_pts[:, 2] + cam.cx
    v = cam.fy * cam_pts[:, 1] / cam_pts[:, 2] + cam.cy
    assert u.min() > 10 and u.max() < 629 and v.min() > 10 and v.max() < 469
    left = rim[:, 1] > 0.3                                            # robot's view: left is left
    assert u[left].max() < cam.cx < u[~left & (rim[:, 1] < -0.3)].min()
    assert Camera.from_json(cam.to_json()).extra["source"] == "likeme simulator"


def test_frames_have_kinect_shapes_and_types(scene):
    _, data, _, kinect = scene
    frame = kinect.render(data, rng=np.random.default_rng(0), time=1.5)
    assert frame.color.shape == (480, 640, 3) and frame.color.dtype == np.uint8
    assert frame.depth.shape == (480, 640) and frame.depth.dtype == np.uint16
    assert frame.time == 1.5
    assert 1600 < np.median(frame.depth[200:280, 280:360]) < 1750    # the table top [mm]


@pytest.mark.parametrize("noisy", [False, True])
def test_object_pixels_back_project_onto_the_object(scene, noisy):
    _, data, clean, kinect_noisy = scene
    kinect = kinect_noisy if noisy else clean
    rng = np.random.default_rng(1)
    bg = kinect.render(data, rng=rng, hide_groups=(layout.GROUP_OBJECTS,)).depth.astype(int)
    depth = kinect.render(data, rng=rng).depth.astype(int)
    v, u = np.mgrid[0:480, 0:640]
    table = kinect.camera.pixels_to_table(u, v, bg / 1000.0)          # the floor is noisier
    on_table = (np.hypot(table[:, 0], table[:, 1]) < layout.TABLE_RADIUS).reshape(bg.shape)
    fg = on_table & (depth > 0) & (bg > 0) & (bg - depth > 15)
    _, labels, stats, _ = cv2.connectedComponentsWithStats(fg.astype(np.uint8))
    blob = 1 + np.argmax(stats[1:, cv2.CC_STAT_AREA])                # noise makes specks
    assert stats[blob, cv2.CC_STAT_AREA] > 400
    v, u = np.nonzero(labels == blob)
    pts = kinect.camera.pixels_to_table(u, v, depth[v, u] / 1000.0)
    top = pts[pts[:, 2] > 2 * BOX_HALF[2] - 0.015]
    assert len(top) > 0.6 * len(pts)
    assert np.linalg.norm(top[:, :2].mean(axis=0) - BOX_XY) < 0.01
    assert abs(np.median(top[:, 2]) - 2 * BOX_HALF[2]) < 0.005
    assert np.median(bg[v, u] - depth[v, u]) > 70                     # 8 cm box, nearer [mm]


def test_table_pixels_back_project_onto_the_table_plane(scene):
    _, data, kinect, _ = scene
    depth = kinect.render(data, rng=np.random.default_rng(0),
                          hide_groups=(layout.GROUP_OBJECTS,)).depth
    v, u = np.mgrid[0:480:4, 0:640:4]
    pts = kinect.camera.pixels_to_table(u, v, depth[v, u] / 1000.0)
    on_table = np.hypot(pts[:, 0], pts[:, 1]) < layout.TABLE_RADIUS - 0.03
    assert on_table.sum() > 5000
    assert np.abs(pts[on_table, 2]).max() < 0.003


def test_noise_is_kinect_like_and_seeded(scene):
    _, data, clean, noisy = scene
    ref = clean.render(data, rng=np.random.default_rng(0)).depth.astype(int)
    a = noisy.render(data, rng=np.random.default_rng(5))
    b = noisy.render(data, rng=np.random.default_rng(5))
    c = noisy.render(data, rng=np.random.default_rng(6))
    assert np.array_equal(a.depth, b.depth) and np.array_equal(a.color, b.color)
    assert not np.array_equal(a.depth, c.depth)
    table = (ref > 1500) & (ref < 1800) & (a.depth > 0)
    error = a.depth.astype(int)[table] - ref[table]
    assert 3.0 < error.std() < 7.0 and abs(error.mean()) < 0.5      # sigma(1.7 m) ~ 4.5 mm
    assert 0.0005 < (a.depth == 0).mean() < 0.02                      # a few dropouts
    assert np.abs(a.color.astype(int) - clean.render(data, rng=np.random.default_rng(0))
                  .color.astype(int)).max() <= 2


def test_no_surface_or_out_of_range_is_no_reading():
    model = _scene(floor=False)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    for noise in (False, True):
        kinect = Kinect(model, noise=noise)
        depth = kinect.render(data, rng=np.random.default_rng(0)).depth
        kinect.close()
        assert depth[:, :40].max() == 0 and depth[:, -40:].max() == 0   # beyond the table
        assert np.median(depth[200:280, 280:360]) > 1500                # the table


def test_hide_groups_and_the_hand_group_is_drawn(scene):
    model, data, kinect, _ = scene
    mocap = model.body_mocapid[model.body(layout.HAND_BODY).id]
    data.mocap_pos[mocap] = (0.3, 0.2, 0.05)
    mujoco.mj_forward(model, data)
    try:
        rng = np.random.default_rng(0)
        shown = kinect.render(data, rng=rng)
        hidden = kinect.render(data, rng=rng, hide_groups=(layout.GROUP_HAND,))
        assert _skin(shown.color).sum() > 1000                           # group 3 is drawn
        assert _skin(hidden.color).sum() == 0
    finally:
        data.mocap_pos[mocap] = layout.HAND_PARK
        mujoco.mj_forward(model, data)


def test_a_model_without_the_kinect_is_an_error():
    with pytest.raises(UnknownNameError, match="kinect"):
        Kinect(_scene(camera=False))


def test_tabletop_frames_show_objects_and_no_skin():
    from likeme.world import Tabletop

    table = Tabletop()
    table.reset({"p": ("pear", "left"), "l": ("lemon", "right"), "c": ("chicken", "right")},
                seed=4)
    try:
        bg, frame = table.observe_background(), table.observe()
        cam = table.camera
        for name in ("p", "l", "c"):
            centre = table.data.xpos[table.model.body(name).id] + (0, 0, 0.02)
            pc = (centre - cam.camera_to_table[:3, 3]) @ cam.camera_to_table[:3, :3]
            u = int(round(cam.fx * pc[0] / pc[2] + cam.cx))
            v = int(round(cam.fy * pc[1] / pc[2] + cam.cy))
            near = bg.depth[v - 2:v + 3, u - 2:u + 3].astype(int) - \
                frame.depth[v - 2:v + 3, u - 2:u + 3].astype(int)
            assert np.median(near) > 15, name
        count, _, stats, _ = cv2.connectedComponentsWithStats(_skin(frame.color).astype(np.uint8))
        assert count == 1 or stats[1:, cv2.CC_STAT_AREA].max() < 50
    finally:
        table.close()
