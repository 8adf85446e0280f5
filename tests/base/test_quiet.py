"""Native layers are quiet: libpng's and MuJoCo's own messages never reach the terminal
(or the working folder); likeme's one line is all the user sees."""

from __future__ import annotations

import os
import struct
import zlib

import cv2
import numpy as np

from likeme.base.quiet import native_stderr


def test_what_native_code_writes_to_fd_2_is_caught_and_fd_2_restored(capfd):
    with native_stderr() as caught:
        os.write(2, b"libfoo warning: something\n")  # as C code writes: no sys.stderr
    os.write(2, b"after\n")
    assert caught == ["libfoo warning: something"]
    assert capfd.readouterr().err == "after\n"


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(
        ">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def test_a_png_libpng_warns_about_decodes_silently(tmp_path, capfd):
    from likeme.perception.recording import _read_png

    ok, buf = cv2.imencode(".png", np.full((4, 4, 3), 7, np.uint8))
    data = bytes(buf)
    bad_profile = _chunk(b"iCCP", b"bad\x00\x00" + zlib.compress(b"junk" * 10))
    path = tmp_path / "0.color.png"
    path.write_bytes(data[:33] + bad_profile + data[33:])  # after IHDR
    img = _read_png(path)
    assert img.shape == (4, 4, 3) and (img == 7).all()
    assert capfd.readouterr().err == ""


def test_mujoco_warnings_are_counted_not_printed_nor_logged(tmp_path, monkeypatch, capfd):
    import mujoco

    from likeme.world.quiet import quiet_mujoco

    monkeypatch.chdir(tmp_path)
    quiet_mujoco()
    model = mujoco.MjModel.from_xml_string(
        '<mujoco><worldbody><body><freejoint/><geom size="0.1"/></body></worldbody></mujoco>')
    data = mujoco.MjData(model)
    data.qvel[:] = 1e300
    mujoco.mj_step(model, data)
    assert data.warning[mujoco.mjtWarning.mjWARN_BADQVEL].number == 1  # still counted
    assert capfd.readouterr().err == "" and list(tmp_path.iterdir()) == []
