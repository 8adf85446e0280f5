"""Hostile and odd recordings: decompression bombs refused before decoding (fast, small
memory), and the messages of a NaN time, zero frames and an all-zero background naming
their file or folder."""

from __future__ import annotations

import json
import subprocess
import sys
import time
import zlib

import cv2
import numpy as np
import pytest

from likeme.base.errors import CameraError, FrameError
from likeme.perception import Frame, load_recording, save_recording, watch
from likeme.perception.frames import MAX_PIXELS, look_at
from likeme.perception.recording import read_frame


def _chunk(kind: bytes, body: bytes) -> bytes:
    return (len(body).to_bytes(4, "big") + kind + body
            + zlib.crc32(kind + body).to_bytes(4, "big"))


def _bomb_png(width: int, height: int, *, depth: bool) -> bytes:
    """A valid PNG header of a huge all-zero image whose data compresses to almost
    nothing (only the first rows are given; libpng would allocate the whole image)."""
    bits, colour = (16, 0) if depth else (8, 2)
    ihdr = width.to_bytes(4, "big") + height.to_bytes(4, "big") + bytes([bits, colour, 0, 0, 0])
    row = 1 + width * (2 if depth else 3)
    idat = zlib.compress(b"\0" * row * 64, 9)
    return b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", ihdr) + _chunk(b"IDAT", idat) \
        + _chunk(b"IEND", b"")


def _small_folder(tmp_path, n_frames: int = 2, *, depth_mm: int = 900):
    camera = look_at((0.0, -0.9, 0.9), (0.0, 0.0, 0.0), width=64, height=48, fx=60, fy=60)
    frame = Frame(color=np.full((48, 64, 3), 90, np.uint8),
                  depth=np.full((48, 64), depth_mm, np.uint16))
    frames = [Frame(frame.color, frame.depth, time=i / 30) for i in range(n_frames)]
    return save_recording(tmp_path / "rec", camera, frame, frames), camera


def test_a_bomb_folder_is_refused_in_under_a_second(tmp_path):
    folder, camera = _small_folder(tmp_path)
    data = camera.to_json()
    data.update(width=16384, height=16384, cx=8191.5, cy=8191.5)
    (folder / "camera.json").write_text(json.dumps(data))
    for stem in ("background", "000000", "000001"):
        (folder / f"{stem}.color.png").write_bytes(_bomb_png(16384, 16384, depth=False))
        (folder / f"{stem}.depth.png").write_bytes(_bomb_png(16384, 16384, depth=True))
    start = time.perf_counter()
    with pytest.raises(CameraError, match=r"camera\.json: a 16384x16384 image is more than "
                                          rf"the maximum of {MAX_PIXELS} pixels"):
        load_recording(folder)
    assert time.perf_counter() - start < 1.0


def test_a_bomb_png_is_refused_before_decoding(tmp_path):
    color, depth = tmp_path / "x.color.png", tmp_path / "x.depth.png"
    color.write_bytes(_bomb_png(16000, 16000, depth=False))
    depth.write_bytes(_bomb_png(16000, 16000, depth=True))
    code = ("import sys, time; from pathlib import Path;"
            "from likeme.perception.recording import read_frame;"
            "from likeme.base.errors import FrameError;\nstart = time.perf_counter()\n"
            "try:\n    read_frame(Path(sys.argv[1]), Path(sys.argv[2]))\n"
            "except FrameError as exc:\n    print(exc)\n"
            "print(time.perf_counter() - start, [line.split()[1] for line in "
            "open('/proc/self/status') if line.startswith('VmHWM')][0])")
    done = subprocess.run([sys.executable, "-c", code, str(color), str(depth)],
                          capture_output=True, text=True, timeout=60, check=True)
    message, figures = done.stdout.splitlines()
    assert "x.color.png: a 16000x16000 image is more than the maximum" in message
    seconds, max_rss_kb = figures.split()
    assert float(seconds) < 1.0
    assert int(max_rss_kb) < 300 * 1024  # the interpreter, numpy and OpenCV, no image


def test_decoded_size_must_match_the_header(tmp_path):
    ok, buf = cv2.imencode(".png", np.zeros((8, 8, 3), np.uint8))
    data = bytearray(buf.tobytes())
    data[16:24] = (9).to_bytes(4, "big") + (8).to_bytes(4, "big")  # header says 9x8
    data[29:33] = zlib.crc32(bytes(data[12:29])).to_bytes(4, "big")
    path = tmp_path / "x.color.png"
    path.write_bytes(bytes(data))
    ok, dbuf = cv2.imencode(".png", np.zeros((8, 8), np.uint16))
    (tmp_path / "x.depth.png").write_bytes(dbuf.tobytes())
    with pytest.raises(FrameError, match=r"x\.color\.png: "):
        read_frame(path, tmp_path / "x.depth.png")


def test_nan_in_times_names_the_line(tmp_path):
    folder, _ = _small_folder(tmp_path, 3)
    (folder / "times.txt").write_text("0.0\nnan\n0.1\n")
    with pytest.raises(FrameError, match=r"times\.txt:2: 'nan' is not a finite time"):
        load_recording(folder)
    (folder / "times.txt").write_text("0.0\n0.1\n")
    with pytest.raises(FrameError, match=r"times\.txt: has 2 times for 3 frames"):
        load_recording(folder)


def test_zero_frames_names_the_folder(tmp_path):
    folder, _ = _small_folder(tmp_path, 0)
    with pytest.raises(FrameError, match=rf"{folder}: no frames"):
        watch(load_recording(folder))


def test_an_all_zero_background_names_its_file(tmp_path):
    folder, _ = _small_folder(tmp_path, 1, depth_mm=0)
    with pytest.raises(FrameError, match=r"rec/background\.depth\.png: .*no readings"):
        watch(load_recording(folder))


def test_an_oversized_camera_json_is_refused_before_reading(tmp_path):
    folder, _ = _small_folder(tmp_path, 1)
    with open(folder / "camera.json", "ab") as fh:
        fh.truncate(64 << 20)  # sparse: 64 MiB declared, nothing to read
    with pytest.raises(CameraError, match=r"camera\.json: camera file is 67108864 bytes, "
                                          "more than the limit"):
        load_recording(folder)
