"""``likeme watch`` and ``likeme look`` in a real subprocess, on a recorded folder of
procedural frames; bad input gives one stderr line, exit 2, no traceback."""

from __future__ import annotations

import json
import subprocess

import cv2
import numpy as np
import pytest

from likeme.perception import look_at, save_recording
from likeme.perception.synthetic import Ellipsoid, demonstration, render
from tests.commands.cli_run import likeme

PEAR = Ellipsoid((0.05, 0.28, 0.03), (0.05, 0.03, 0.03), (120, 180, 60), yaw=0.5)
LEMON = Ellipsoid((-0.2, -0.25, 0.04), (0.04, 0.04, 0.04), (230, 210, 40))


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    camera = look_at((-0.5, 0.0, 1.5), (0.0, 0.0, 0.0), up=(1, 0, 0))
    rng = np.random.default_rng(50)
    frames = demonstration(camera, [PEAR, LEMON], mover=0, target=(0.05, -0.28),
                           lifted=True, rng=rng)
    out = tmp_path_factory.mktemp("cli") / "demo"
    return save_recording(out, camera, render(camera, rng=rng, noise_mm=2.0), frames)


def _one_error_line(proc: subprocess.CompletedProcess, text: str) -> None:
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and text in lines[0], proc.stderr
    assert "Traceback" not in proc.stderr


def test_watch_json(folder):
    proc = likeme("watch", str(folder), "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["frames_used"] == 24 and out["frames_skipped"] == 0
    moved = [o for o in out["objects"] if o["motion"] != "none"]
    assert len(out["objects"]) == 2 and len(moved) == 1
    assert {k: moved[0][k] for k in ("initial", "final", "motion")} == \
        {"initial": "left", "final": "right", "motion": "place"}
    assert set(moved[0]) >= {"id", "centroid_start", "centroid_end"}
    assert abs(moved[0]["centroid_end"][1] + 0.28) < 0.01


def test_watch_table(folder):
    proc = likeme("watch", str(folder), "--track")
    assert proc.returncode == 0, proc.stderr
    assert "24 frames used, 0 skipped, 2 object(s)" in proc.stdout
    assert "left -> right" in proc.stdout and "place" in proc.stdout


def test_look_writes_an_overlay(folder, tmp_path):
    out = tmp_path / "look.png"
    proc = likeme("look", str(folder), "--frame", "10", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    img = cv2.imread(str(out))
    assert img is not None and img.shape == (480, 640, 3)
    assert "2 object(s)" in proc.stdout
    proc = likeme("look", str(folder), "--frame", "3", cwd=tmp_path)
    assert proc.returncode == 0 and (tmp_path / "look-000003.png").exists()


def test_bad_input(folder, tmp_path):
    _one_error_line(likeme("watch", str(tmp_path / "nowhere")), "no such folder")
    _one_error_line(likeme("look", str(folder), "--frame", "99", "--out",
                           str(tmp_path / "x.png")), "no frame 99")
    _one_error_line(likeme("look", str(folder), "--frame", "1", "--out",
                           str(tmp_path / "x.jpg")), "must end in .png")
    _one_error_line(likeme("watch", str(folder), "--lift", "-1"), "--lift")
    broken = tmp_path / "broken"
    broken.mkdir()
    for path in folder.iterdir():
        (broken / path.name).write_bytes(path.read_bytes())
    (broken / "000002.color.png").unlink()
    _one_error_line(likeme("watch", str(broken)), "000002.color.png: missing")
    (broken / "000002.depth.png").unlink()
    data = json.loads((broken / "camera.json").read_text())
    del data["cx"]
    (broken / "camera.json").write_text(json.dumps(data))
    _one_error_line(likeme("watch", str(broken), "--json"), "missing key(s) cx")


def test_unusable_frames_warn_and_are_skipped(folder, tmp_path):
    copy = tmp_path / "gaps"
    copy.mkdir()
    for path in folder.iterdir():
        (copy / path.name).write_bytes(path.read_bytes())
    cv2.imwrite(str(copy / "000005.depth.png"), np.zeros((480, 640), np.uint16))
    data = (copy / "000008.depth.png").read_bytes()
    (copy / "000008.depth.png").write_bytes(data[:len(data) // 2])          # truncated
    data = bytearray((copy / "000011.color.png").read_bytes())
    data[200:210] = b"0123456789"                                           # corrupted
    (copy / "000011.color.png").write_bytes(bytes(data))
    proc = likeme("watch", str(copy), "--json")
    assert proc.returncode == 0
    assert json.loads(proc.stdout)["frames_skipped"] == 3
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 3
    assert all(line.startswith("likeme watch: warning: frame") for line in lines)
    assert "unusable" in lines[0] and "truncated" in lines[1] and "CRC" in lines[2]


def test_watch_overlay_strip_and_confidence(folder, tmp_path):
    out_dir = tmp_path / "seen"
    proc = likeme("watch", str(folder), "--json", "--overlay", str(out_dir))
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    moved = [o for o in out["objects"] if o["motion"] != "none"]
    assert out["uncertain"] is False and out["warnings"] == [] and out["hand_frames"] > 5
    assert moved[0]["confidence"] == 1.0 and moved[0]["uncertain"] is False
    assert all(o["doubts"] == [] for o in out["objects"])
    strip = cv2.imread(str(out_dir / "strip.png"))
    assert strip is not None and strip.shape[1] == 6 * 320 and strip.shape[0] > 240
    assert len(list(out_dir.glob("*.overlay.png"))) == 6
