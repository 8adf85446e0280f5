"""The frame-folder format: round trip, and every bad folder a clear one-line error."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest
from perception_scenes import OBJECTS

from likeme.base.errors import CameraError, FrameError
from likeme.perception import Background, Camera, load_recording, save_recording, watch
from likeme.perception.synthetic import demonstration, render


@pytest.fixture(scope="module")
def demo(camera):
    rng = np.random.default_rng(30)
    return demonstration(camera, OBJECTS, mover=0, target=(0.05, -0.28), lifted=False,
                         rng=rng)


@pytest.fixture()
def folder(tmp_path, camera, background_frame, demo):
    return save_recording(tmp_path / "rec", camera, background_frame, demo)


def test_round_trip_is_exact(folder, camera, background_frame, demo):
    rec = load_recording(folder)
    assert len(rec) == len(demo)
    assert rec.camera.to_json() == camera.to_json()
    assert np.array_equal(rec.background.depth, background_frame.depth)
    for i in (0, len(demo) - 1):
        assert np.array_equal(rec[i].color, demo[i].color)
        assert np.array_equal(rec[i].depth, demo[i].depth)
        assert rec[i].time == pytest.approx(demo[i].time, abs=1e-6)
    assert sorted(p.name for p in folder.iterdir())[:4] == [
        "000000.color.png", "000000.depth.png", "000001.color.png", "000001.depth.png"]
    assert not list(folder.glob("*.tmp"))


def test_save_refuses_to_mix_recordings(folder, camera, background_frame, demo):
    with pytest.raises(FrameError, match="already holds a recording"):
        save_recording(folder, camera, background_frame, demo)
    save_recording(folder, camera, background_frame, demo[:3], overwrite=True)
    assert len(load_recording(folder)) == 3


def test_missing_depth_file_is_named(folder):
    (folder / "000004.depth.png").unlink()
    with pytest.raises(FrameError, match=r"000004\.depth\.png: missing"):
        load_recording(folder)


def test_camera_json_missing_keys(folder):
    data = json.loads((folder / "camera.json").read_text())
    del data["fx"], data["table_radius"]
    (folder / "camera.json").write_text(json.dumps(data))
    with pytest.raises(CameraError, match=r"camera\.json: missing key\(s\) fx, table_radius"):
        load_recording(folder)
    data.update(fx=500.0, table_radius=0.6, width=10**9)
    (folder / "camera.json").write_text(json.dumps(data))
    with pytest.raises(CameraError, match="width must be at most"):
        load_recording(folder)
    (folder / "camera.json").unlink()
    with pytest.raises(CameraError, match="no such camera file"):
        load_recording(folder)


def test_wrong_images_are_named_and_skipped_by_watch(folder, demo):
    big = np.zeros((960, 1280), np.uint16)
    cv2.imwrite(str(folder / "000003.depth.png"), big)                       # oversize
    cv2.imwrite(str(folder / "000005.depth.png"), demo[5].depth.astype(np.uint8))  # 8-bit
    (folder / "000007.color.png").write_bytes(b"not a png")                   # corrupt
    rec = load_recording(folder)
    with pytest.raises(FrameError, match=r"000003\.depth\.png: image is 1280x960 but camera"):
        rec[3]
    with pytest.raises(FrameError, match=r"000005\.depth\.png: expected a 16-bit"):
        rec[5]
    with pytest.raises(FrameError, match=r"000007\.color\.png: not a readable PNG"):
        rec[7]
    w = watch(rec)
    assert [i for i, _ in w.skipped] == [3, 5, 7] and w.frames_used == len(demo) - 3
    assert w.moved[0].final == "right"


def test_background_problems(folder, camera):
    cv2.imwrite(str(folder / "background.depth.png"), np.zeros((480, 640, 3), np.uint8))
    with pytest.raises(FrameError, match=r"background\.depth\.png: expected a 16-bit"):
        load_recording(folder)


def test_camera_json_accepts_extra_keys_and_a_skin_model(tmp_path, camera, background_frame):
    cam = Camera.from_json({**camera.to_json(), "skin": {"hue_centre": 5.0}, "kinds": ["pear"]})
    rec = load_recording(save_recording(tmp_path / "r", cam, background_frame,
                                        [render(cam, OBJECTS)]))
    assert rec.camera.extra["skin"] == {"hue_centre": 5.0}
    bad = Camera.from_json({**camera.to_json(), "skin": {"hue": 5.0}})
    with pytest.raises(CameraError, match="unknown skin key"):
        watch([render(bad, OBJECTS)], camera=bad,
              background=Background.from_frames([background_frame]))


def _failing(frames, after: int):
    """The frames, then an exception midway, as a crash while recording would."""
    for i, frame in enumerate(frames):
        if i == after:
            raise KeyboardInterrupt
        yield frame


def test_a_save_that_fails_midway_leaves_no_partial_folder(tmp_path, camera,
                                                           background_frame, demo):
    target = tmp_path / "new"
    with pytest.raises(KeyboardInterrupt):
        save_recording(target, camera, background_frame, _failing(demo, 3))
    assert not target.exists() and list(tmp_path.iterdir()) == []


def test_a_failed_overwrite_keeps_the_old_recording_and_other_files(
        folder, camera, background_frame, demo):
    (folder / "notes.txt").write_text("mine")
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    bad = [*demo[:2], demo[2].__class__(color=demo[2].color[:5], depth=demo[2].depth,
                                        time=demo[2].time)]
    with pytest.raises(FrameError):
        save_recording(folder, camera, background_frame, bad, overwrite=True)
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before
    assert [p.name for p in folder.parent.iterdir()] == [folder.name]
    save_recording(folder, camera, background_frame, demo[:2], overwrite=True)
    assert len(load_recording(folder)) == 2 and (folder / "notes.txt").read_text() == "mine"
    assert [p.name for p in folder.parent.iterdir()] == [folder.name]
