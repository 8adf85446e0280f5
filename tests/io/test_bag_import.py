"""ROS bags in: bags written with rosbags itself (rosbag2 sqlite3 and MCAP, ROS 1) import as
recorded-frame folders that perception (`likeme watch`) reads as it reads the original;
every bad bag is one line naming topic and bag, exit 2, and nothing written."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from bags import COLOR, DEPTH, INFO, OPTICAL, write_bag

from likeme.io.bag_import import import_bag
from likeme.io.rosbag import BagError
from likeme.perception import load_recording, look_at, save_recording
from likeme.perception.synthetic import Ellipsoid, demonstration, render

PEAR = Ellipsoid((0.05, 0.28, 0.03), (0.05, 0.03, 0.03), (120, 180, 60), yaw=0.5)
LEMON = Ellipsoid((-0.2, -0.25, 0.04), (0.04, 0.04, 0.04), (230, 210, 40))
PERIOD = 66_666_667  # [ns] 15 frames/s, the synthetic demonstration's rate


def likeme(*args, env=None, code=None):
    cmd = [sys.executable, "-c", code, *map(str, args)] if code else \
        [sys.executable, "-m", "likeme.cli", *map(str, args)]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    camera = look_at((-0.5, 0.0, 1.5), (0.0, 0.0, 0.0), up=(1, 0, 0))
    background = render(camera, rng=np.random.default_rng(1), noise_mm=2.0, dropout=0.01)
    frames = demonstration(camera, (PEAR, LEMON), mover=0, target=(0.05, -0.28),
                           lifted=False, rng=np.random.default_rng(30))
    root = tmp_path_factory.mktemp("bags")
    original = save_recording(root / "original", camera, background, frames)
    watched = likeme("watch", original, "--json")
    assert watched.returncode == 0, watched.stderr
    pose = root / "camera.json"
    camera.save(pose)
    return {"camera": camera, "background": background, "frames": frames, "root": root,
            "pose": pose, "watch": json.loads(watched.stdout)}


def _args(bag, out, pose):
    return ["import-bag", bag, "--color", COLOR, "--depth", DEPTH, "--info", INFO,
            "--pose", pose, "-o", out]


def _same_frames(rec, scene):
    cam, n = scene["camera"], len(scene["frames"]) + 1  # the background pair is frame 0
    assert len(rec) == n and rec.camera.camera_to_table.tolist() == cam.camera_to_table.tolist()
    assert (rec.camera.fx, rec.camera.cx, rec.camera.width) == (cam.fx, cam.cx, cam.width)
    assert rec.camera.extra["ros"]["frame_id"] == OPTICAL
    assert np.array_equal(rec.background.depth, scene["background"].depth)
    for k in (1, n // 2, n - 1):
        assert np.array_equal(rec[k].color, scene["frames"][k - 1].color)
        assert np.array_equal(rec[k].depth, scene["frames"][k - 1].depth)
    np.testing.assert_allclose(rec.times, np.arange(n) * PERIOD / 1e9, atol=1e-9)


def test_rosbag2_sqlite3_imports_and_perception_sees_the_demonstration(scene):
    root = scene["root"]
    bag = write_bag(root / "demo-sqlite3", scene["camera"], scene["background"],
                    scene["frames"], storage="sqlite3", depth_offset_ns=3_000_000)
    out = root / "rec-sqlite3"
    proc = likeme(*_args(bag, out, scene["pose"]))
    assert proc.returncode == 0, proc.stderr
    assert f"imported {bag}: {len(scene['frames']) + 1} frames" in proc.stdout
    _same_frames(load_recording(out), scene)
    watched = likeme("watch", out, "--json")
    assert watched.returncode == 0, watched.stderr
    got, want = json.loads(watched.stdout)["objects"], scene["watch"]["objects"]
    assert [(o["initial"], o["final"], o["motion"]) for o in got] == \
        [(o["initial"], o["final"], o["motion"]) for o in want]
    assert ("left", "right", "push") in [(o["initial"], o["final"], o["motion"]) for o in got]


@pytest.mark.parametrize("storage", ["mcap", "ros1"])
def test_mcap_and_ros1_bags_import_the_same_frames(scene, storage):
    root = scene["root"]
    bag = write_bag(root / f"demo-{storage}", scene["camera"], scene["background"],
                    scene["frames"], storage=storage, depth_offset_ns=-3_000_000)
    res = import_bag(bag, root / f"rec-{storage}", color=COLOR, depth=DEPTH, info=INFO,
                     pose=scene["pose"])
    assert res.unpaired_color == res.unpaired_depth == 0
    _same_frames(load_recording(res.folder), scene)


def test_bgr8_and_32fc1_metres_give_the_same_frames(scene, tmp_path):
    frames = scene["frames"][:4]
    bag = write_bag(tmp_path / "bag", scene["camera"], scene["background"], frames,
                    storage="mcap", color_encoding="bgr8", depth_encoding="32FC1")
    res = import_bag(bag, tmp_path / "rec", color=COLOR, depth=DEPTH, info=INFO,
                     pose=scene["pose"], background_at=0.1)
    assert res.frames == 5 and res.background == 1  # 0.1 s is nearest the second pair
    rec = load_recording(tmp_path / "rec")
    assert np.array_equal(rec.background.color, frames[0].color)
    for k in range(1, 5):
        assert np.array_equal(rec[k].color, frames[k - 1].color)
        assert np.array_equal(rec[k].depth, frames[k - 1].depth)


def test_pose_from_a_matrix_and_from_tf_static(scene, tmp_path):
    cam = scene["camera"]
    pose = cam.camera_to_table
    base = np.eye(4)
    base[:3, 3] = (-0.7, 0.1, 0.2)  # table -> robot base -> camera optical frame
    chain = [("table", "base_link", base), ("base_link", OPTICAL, np.linalg.inv(base) @ pose)]
    bag = write_bag(tmp_path / "bag", cam, scene["background"], scene["frames"][:2],
                    tf_chain=chain)
    import_bag(bag, tmp_path / "tf", color=COLOR, depth=DEPTH, info=INFO, tf="table")
    np.testing.assert_allclose(load_recording(tmp_path / "tf").camera.camera_to_table, pose,
                               atol=1e-9)
    matrix = tmp_path / "pose.json"
    matrix.write_text(json.dumps(pose.tolist()))
    res = import_bag(bag, tmp_path / "m", color=COLOR, depth=DEPTH, info=INFO, pose=matrix,
                     table_radius=0.5)
    cam2 = load_recording(res.folder).camera
    assert cam2.table_radius == 0.5 and np.allclose(cam2.camera_to_table, pose)
    with pytest.raises(BagError, match=r"no chain of static transforms from 'world'"):
        import_bag(bag, tmp_path / "w", color=COLOR, depth=DEPTH, info=INFO, tf="world")
    assert not (tmp_path / "w").exists()


@pytest.fixture(scope="module")
def small(scene):
    return scene["camera"], scene["background"], scene["frames"][:2]


@pytest.mark.parametrize("case, message", [
    ("no-color", "no topic '/camera/rgb' (--color); topics in the bag: /camera/color/image_raw"),
    ("no-info-topic", "no topic '/camera/info' (--info)"),
    ("no-info-message", "no CameraInfo message on topic '/camera/color/info' (--info)"),
    ("encoding", "topic '/camera/depth/image_raw': unsupported depth encoding '8UC1'"),
    ("no-overlap", "colour on '/camera/color/image_raw' ("),
    ("info-type", "topic '/camera/depth/image_raw' (--info) carries sensor_msgs/msg/Image"),
])
def test_bad_bag_is_one_line_exit_2_and_nothing_written(small, scene, tmp_path, case, message):
    camera, background, frames = small
    kw = {"with_info": case != "no-info-message",
          "depth_encoding": "8UC1" if case == "encoding" else "16UC1",
          "depth_offset_ns": 10**9 if case == "no-overlap" else 0}
    if case == "encoding":
        frames = [type(f)(color=f.color, depth=(f.depth // 256).astype(np.uint8), time=f.time)
                  for f in frames]
        background = frames[0]
    bag = write_bag(tmp_path / "bag", camera, background, frames, period_ns=10**8, **kw)
    args = _args(bag, tmp_path / "out", scene["pose"])
    if case == "no-color":
        args[3] = "/camera/rgb"
    if case == "no-info-topic":
        args[7] = "/camera/info"
    if case == "info-type":
        args[7] = DEPTH
    proc = likeme(*args)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1, proc.stderr
    assert str(bag) in proc.stderr and message in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bag"]


def test_existing_output_and_missing_bag_are_refused(small, scene, tmp_path):
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "keep.txt").write_text("mine")
    proc = likeme(*_args(tmp_path / "nobag", tmp_path / "out", scene["pose"]))
    assert proc.returncode == 2 and "out: already exists" in proc.stderr
    proc = likeme(*_args(tmp_path / "nobag", tmp_path / "new", scene["pose"]))
    assert proc.returncode == 2 and "nobag: no such bag" in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_missing_extra_says_which_to_install(scene, tmp_path):
    code = ("import sys; sys.modules['rosbags'] = None; from likeme.cli import main; "
            "sys.exit(main(sys.argv[1:]))")
    proc = likeme(*_args(tmp_path / "bag", tmp_path / "out", scene["pose"]), code=code)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip().endswith("install the 'ros' extra: pip install 'likeme[ros]'")
    assert proc.stderr.count("\n") == 1
