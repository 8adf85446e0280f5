"""The simulated human: place lifts, push slides, the hand crosses the table edge, seeded."""
# ruff: noqa: E402  (MUJOCO_GL must be chosen before mujoco is imported)

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import cv2
import mujoco
import numpy as np
import pytest

from likeme.base.errors import UnknownNameError, WorldError
from likeme.spec import load_domain
from likeme.world import layout
from likeme.world.camera import Kinect, kinect_mjcf
from likeme.world.human import ARM_CLEARANCE, demonstrate, hand_mjcf

R = layout.TABLE_RADIUS
PAPER = load_domain(None)


def _world(start=(0.10, -0.25), others=()):
    """Floor, table, a free box resting at ``start`` (and one at each of ``others``), the
    Kinect and the hand; settled."""
    extra = "".join(f"""<body name="other{i}" pos="{x} {y} 0.0305"><freejoint/>
<geom type="box" size="0.04 0.04 0.03" rgba="0.2 0.2 0.7 1" group="{layout.GROUP_OBJECTS}"
      mass="0.15"/></body>""" for i, (x, y) in enumerate(others))
    model = mujoco.MjModel.from_xml_string(f"""<mujoco><option timestep="0.002"/>
<visual><global offwidth="640" offheight="480"/>
<headlight ambient="0.35 0.35 0.35" diffuse="0.2 0.2 0.2"/></visual><worldbody>
<light pos="0 0 3" dir="0 0.2 -1" directional="true" diffuse="0.7 0.7 0.7"/>
<geom type="plane" size="3 3 0.1" pos="0 0 {layout.FLOOR_Z}" rgba="0.4 0.4 0.4 1"/>
<geom type="cylinder" size="{R} 0.02" pos="0 0 -0.02" rgba="0.8 0.8 0.82 1"/>
<body name="box" pos="{start[0]} {start[1]} 0.0305"><freejoint/>
<geom type="box" size="0.045 0.035 0.03" rgba="0.2 0.6 0.2 1" group="{layout.GROUP_OBJECTS}"
      mass="0.15"/></body>{extra}
{kinect_mjcf()}{hand_mjcf()}</worldbody></mujoco>""")
    data = mujoco.MjData(model)
    for _ in range(100):
        mujoco.mj_step(model, data)
    return model, data


def _skin(color: np.ndarray) -> np.ndarray:
    hsv = cv2.cvtColor(color, cv2.COLOR_RGB2HSV).astype(int)
    h, s, v = hsv[..., 0], hsv[..., 1], hsv[..., 2]
    return ((h <= 20) | (h >= 160)) & (s > 50) & (v > 50)


def _plane_radius(camera) -> np.ndarray:
    """(H, W): distance from the table centre where each pixel's ray meets the table plane."""
    v, u = np.mgrid[0:camera.height, 0:camera.width]
    rays = np.stack([(u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, np.ones(u.shape)],
                    axis=-1) @ camera.camera_to_table[:3, :3].T
    origin = camera.camera_to_table[:3, 3]
    hit = origin[:2] + rays[..., :2] * (-origin[2] / rays[..., 2:3])
    return np.hypot(hit[..., 0], hit[..., 1])


def _run(motion, target, *, seed=0, start=(0.10, -0.25)):
    model, data = _world(start)
    kinect = Kinect(model)
    trace: list = []
    frames = demonstrate(model, data, body="box", motion=motion, target=target, kinect=kinect,
                         rng=np.random.default_rng(seed), trace=trace)
    kinect.close()
    return model, data, frames, trace, kinect.camera


def _state(xy) -> str:
    if np.hypot(*xy) > R:
        return "off_table"
    return "left" if xy[1] > 0 else "right"


@pytest.fixture(scope="module", params=[("place", "left"), ("push", "left"),
                                        ("place", "off_table"), ("push", "off_table")])
def demo(request):
    return request.param, _run(*request.param)


@pytest.mark.slow
def test_the_object_ends_in_the_target_state(demo):
    (_motion, target), (model, data, _, trace, _) = demo
    final = data.xpos[model.body("box").id]
    assert _state(final[:2]) == target
    if target == "off_table":
        assert final[2] < -0.3                                   # it fell off the table
    else:
        assert np.linalg.norm(final[:2] - PAPER.regions[target].centre) < 0.07
        assert abs(trace[-1][1][2]) < 0.005                      # put down, resting


def test_place_lifts_and_push_slides(demo):
    (motion, _), (_, _, _, trace, _) = demo
    heights = np.array([p[2] for _, p in trace if np.hypot(p[0], p[1]) < R])
    if motion == "place":
        assert heights.max() >= 0.08
    else:
        assert heights.max() <= 0.01


def test_frames_are_timed_and_the_hand_comes_and_goes(demo):
    _, (_, _, frames, _, _) = demo
    assert 20 <= len(frames) <= 60
    times = np.array([f.time for f in frames])
    assert times[0] == 0.0 and times[-1] <= 4.0
    assert np.allclose(times[:-1], np.arange(len(times) - 1) / 15, atol=0.0011)  # 2 ms steps
    skin = [int(_skin(f.color).sum()) for f in frames]
    assert skin[0] < 20 and skin[-1] < 20                        # before it entered, after it left
    assert np.mean(np.array(skin) > 1000) > 0.6                  # visible most of the time


def test_skin_on_the_table_always_crosses_the_table_edge(demo):
    _, (_, _, frames, _, camera) = demo
    radius = _plane_radius(camera)
    border = np.zeros(radius.shape, dtype=bool)
    border[[0, -1], :] = border[:, [0, -1]] = True
    crossings = 0
    for frame in frames:
        count, labels = cv2.connectedComponents(_skin(frame.color).astype(np.uint8))
        for k in range(1, count):
            blob = labels == k
            if blob.sum() < 50 or radius[blob].min() > R - 0.02:
                continue                                         # not on the table
            assert radius[blob].max() > R + 0.02 or (blob & border).any()
            crossings += 1
    assert crossings >= 10                                       # not vacuous


def _skin_share(model, data) -> float:
    """Share of the hand's pixels that classify as skin, over a few hand poses."""
    mocap = model.body_mocapid[model.body(layout.HAND_BODY).id]
    kinect = Kinect(model, noise=False)
    rng = np.random.default_rng(0)
    hand = skin = 0
    for pos, yaw in [((0.3, -0.2, 0.05), np.pi), ((0.0, 0.3, 0.17), 2.0), ((0.1, -0.4, 0.04), 1.6)]:
        data.mocap_pos[mocap] = pos
        data.mocap_quat[mocap] = (np.cos(yaw / 2), 0, 0, np.sin(yaw / 2))
        mujoco.mj_forward(model, data)
        shown = kinect.render(data, rng=rng)
        hidden = kinect.render(data, rng=rng, hide_groups=(layout.GROUP_HAND,))
        mask = shown.depth != hidden.depth
        hand += mask.sum()
        skin += (mask & _skin(shown.color)).sum()
    kinect.close()
    data.mocap_pos[mocap] = layout.HAND_PARK
    mujoco.mj_forward(model, data)
    assert hand > 5000
    return skin / hand


def test_the_hand_renders_as_skin():
    assert _skin_share(*_world()) > 0.97


@pytest.mark.slow
@pytest.mark.parametrize("motion", ["place", "push"])
def test_the_human_leaves_other_objects_alone(motion):
    model, data = _world(others=[PAPER.regions["left"].centre])
    kinect = Kinect(model)
    other = model.body("other0").id
    before = data.xpos[other].copy()
    demonstrate(model, data, body="box", motion=motion, target="left", kinect=kinect,
                rng=np.random.default_rng(0))
    kinect.close()
    final = data.xpos[model.body("box").id, :2]
    assert _state(final) == "left"
    assert np.linalg.norm(data.xpos[other] - before) < 0.005
    assert np.linalg.norm(final - before[:2]) > 0.1


def test_the_path_keeps_clear_of_the_arm_in_the_scene():
    base = (0.3, 0.1)  # an arm standing beside the nominal path to the left region
    ends = {}
    for arm_base in (layout.ARM_BASE, base):
        model, data = _world()
        kinect = Kinect(model)
        box = model.body("box").id
        start = data.xpos[box, :2].copy()
        demonstrate(model, data, body="box", motion="place", target="left", kinect=kinect,
                    rng=np.random.default_rng(0), arm_base=arm_base)
        kinect.close()
        ends[arm_base] = data.xpos[box, :2].copy()
        assert _state(ends[arm_base]) == "left"
    assert _distance(base, start, ends[layout.ARM_BASE]) < ARM_CLEARANCE  # in the way ...
    assert _distance(base, start, ends[base]) > ARM_CLEARANCE - 0.01      # ... avoided


def _distance(p, a, b) -> float:
    """Distance [m] from point ``p`` to the segment ``a``-``b`` (x, y)."""
    p, a, b = (np.asarray(v, dtype=float) for v in (p, a, b))
    t = np.clip((p - a) @ (b - a) / ((b - a) @ (b - a)), 0.0, 1.0)
    return float(np.linalg.norm(p - a - t * (b - a)))


@pytest.mark.slow
def test_same_seed_same_frames():
    a, b = _run("push", "left", seed=3)[2], _run("push", "left", seed=3)[2]
    assert len(a) == len(b)
    assert all(np.array_equal(x.depth, y.depth) and np.array_equal(x.color, y.color)
               for x, y in zip(a, b, strict=True))


def test_bad_requests_are_clear_errors():
    model, data = _world()
    kinect = Kinect(model)
    rng = np.random.default_rng(0)
    with pytest.raises(UnknownNameError, match="motion"):
        demonstrate(model, data, body="box", motion="throw", target="left", kinect=kinect, rng=rng)
    with pytest.raises(UnknownNameError, match="target"):
        demonstrate(model, data, body="box", motion="place", target="floor", kinect=kinect,
                    rng=rng)
    with pytest.raises(UnknownNameError, match="body"):
        demonstrate(model, data, body="vase", motion="place", target="left", kinect=kinect,
                    rng=rng)
    with pytest.raises(WorldError, match="free joint"):
        demonstrate(model, data, body=layout.HAND_BODY, motion="push", target="left",
                    kinect=kinect, rng=rng)
    data.qpos[:3] = (0.9, 0.0, layout.FLOOR_Z + 0.03)             # the box on the floor
    with pytest.raises(WorldError, match="off the table"):
        demonstrate(model, data, body="box", motion="push", target="left", kinect=kinect,
                    rng=rng)


@pytest.mark.slow
def test_tabletop_demonstrations_are_read_back_by_perception(tmp_path):
    from likeme.perception import load_recording, save_recording, watch
    from likeme.world import Tabletop

    table = Tabletop()
    try:
        table.reset({"c": ("chicken", "right"), "p": ("pear", "left")}, seed=2)
        assert _skin_share(table.model, table.data) > 0.97        # under the scene's lights
        background = table.observe_background()
        pear = table.data.xpos[table.model.body("p").id].copy()
        frames = table.demonstrate("c", motion="place", target="left")
        assert (table.state("c"), table.state("p")) == ("left", "left")
        shift = table.data.xpos[table.model.body("p").id] - pear
        assert np.linalg.norm(shift) < 0.01                      # put down clear of the pear
        save_recording(tmp_path / "demo", table.camera, background, frames)
        seen = watch(load_recording(tmp_path / "demo"))
        moved = [(o.initial, o.final, o.motion) for o in seen.objects if o.motion != "none"]
        assert moved == [("right", "left", "place")]
        frames = table.demonstrate("p", motion="push", target="off_table")
        assert table.state("p") == "off_table"
    finally:
        table.close()
