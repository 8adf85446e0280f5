"""Read and write a recorded-frames folder (the format in docs/reference/formats.md,
"Recording folder": camera.json, the empty table as background PNGs, numbered colour +
depth PNGs).

::

    camera.json                          the Camera (intrinsics, camera_to_table, table_radius, ...)
    background.color.png / .depth.png    the empty table
    000000.color.png / 000000.depth.png  frames in time order (8-bit RGB, 16-bit mm, 0 = no reading)
    times.txt                            optional: one time [s] per frame, else index / fps

Folders are checked when opened (every frame has both files); frames are read lazily,
each checked when read, and every problem is a FrameError or CameraError naming the file.
"""

from __future__ import annotations

import math
import os
import re
import secrets
import shutil
import zlib
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path

import cv2
import numpy as np

from likeme.base.errors import FrameError, os_error_text
from likeme.base.files import make_folder, read_bounded, write_atomic
from likeme.base.quiet import native_stderr
from likeme.perception.frames import MAX_PIXELS, MAX_SIDE, Camera, Frame, validate_frame

__all__ = ["Recording", "load_recording", "save_recording", "read_frame", "write_frame",
           "MAX_PNG_BYTES", "MAX_TIMES_BYTES"]

_NAME = re.compile(r"^(\d+)\.(color|depth)\.png$")
DEFAULT_FPS = 30.0
MAX_FPS = 1e6  # [frames/s] above this a camera.json "fps" is not believed; index / 1 s used
#: Largest PNG file read [bytes], checked before reading: an uncompressed 16-bit RGBA
#: image of MAX_PIXELS is 128 MiB; no real PNG is bigger.
MAX_PNG_BYTES = MAX_PIXELS * 8 + (1 << 20)
#: Largest times.txt read [bytes]: ~30 bytes a line, a day of 30 fps frames fits.
MAX_TIMES_BYTES = 1 << 27


class Recording(Sequence[Frame]):
    """A frame folder: ``camera``, ``background`` (Frame), ``len(rec)``, ``rec[i]`` (lazy)."""

    def __init__(self, folder: Path, camera: Camera, background: Frame,
                 paths: list[tuple[Path, Path]], times: list[float]) -> None:
        self.folder = folder
        self.camera = camera
        self.background = background
        self.paths = paths
        self.times = times

    def __len__(self) -> int:
        return len(self.paths)

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self[j] for j in range(*i.indices(len(self)))]
        color, depth = self.paths[i]
        return read_frame(color, depth, camera=self.camera, time=self.times[i])

    def __iter__(self) -> Iterator[Frame]:
        for i in range(len(self)):
            yield self[i]

    def name(self, i: int) -> str:
        """The file stem of frame ``i`` (e.g. ``'000012'``), for messages."""
        return self.paths[i][0].name.split(".")[0]


def read_frame(color_path: Path, depth_path: Path, *, camera: Camera | None = None,
               time: float = 0.0) -> Frame:
    """Read one colour + depth PNG pair; FrameError naming the file on any problem."""
    color = _read_png(color_path, camera)
    if color.dtype != np.uint8 or color.ndim != 3 or color.shape[2] not in (3, 4):
        raise FrameError(f"{color_path}: expected an 8-bit RGB PNG, got "
                         f"{_describe(color)}")
    code = cv2.COLOR_BGRA2RGB if color.shape[2] == 4 else cv2.COLOR_BGR2RGB
    color = cv2.cvtColor(color, code)
    depth = _read_png(depth_path, camera)
    if depth.ndim != 2 or depth.dtype != np.uint16:
        raise FrameError(f"{depth_path}: expected a 16-bit single-channel PNG in millimetres, "
                         f"got {_describe(depth)}")
    frame = Frame(color=color, depth=depth, time=float(time))
    where = f"{depth_path}"
    if camera is not None and depth.shape != (camera.height, camera.width):
        raise FrameError(f"{where}: image is {depth.shape[1]}x{depth.shape[0]} but camera.json "
                         f"says {camera.width}x{camera.height}")
    if color.shape[:2] != depth.shape:
        raise FrameError(f"{color_path}: colour is {color.shape[1]}x{color.shape[0]} but "
                         f"{depth_path.name} is {depth.shape[1]}x{depth.shape[0]}")
    return validate_frame(frame, camera, where)


def write_frame(folder: Path, stem: str, frame: Frame) -> None:
    """Write ``stem.color.png`` and ``stem.depth.png`` atomically."""
    _write_png(folder / f"{stem}.color.png", cv2.cvtColor(frame.color, cv2.COLOR_RGB2BGR))
    _write_png(folder / f"{stem}.depth.png", frame.depth)


def load_recording(folder: str | Path) -> Recording:
    """Open a frame folder; checks camera.json, the background and that frames pair up."""
    folder = Path(folder)
    if not folder.is_dir():
        raise FrameError(f"{folder}: no such folder")
    camera = Camera.load(folder / "camera.json")
    background = read_frame(folder / "background.color.png", folder / "background.depth.png",
                            camera=camera)
    stems: dict[int, dict[str, Path]] = {}
    for path in folder.iterdir():
        m = _NAME.match(path.name)
        if m:
            stems.setdefault(int(m.group(1)), {})[m.group(2)] = path
    paths = []
    for key in sorted(stems):
        pair = stems[key]
        for kind, other in (("color", "depth"), ("depth", "color")):
            if kind not in pair:
                missing = pair[other].name.replace(f".{other}.", f".{kind}.")
                raise FrameError(f"{folder / missing}: missing ({kind} file of frame "
                                 f"{pair[other].name.split('.')[0]})")
        paths.append((pair["color"], pair["depth"]))
    times = _times(folder, len(paths), camera)
    return Recording(folder, camera, background, paths, times)


def save_recording(folder: str | Path, camera: Camera, background: Frame,
                   frames: Iterable[Frame], *, overwrite: bool = False) -> Path:
    """Write a frame folder; refuses a folder holding a recording unless ``overwrite``.
    Atomic: the frames are written to a temporary sibling folder that is renamed into
    place only when complete, so a failure midway (a bad frame, a full disk, Ctrl-C)
    leaves the folder as it was and no partial frames. Other files of an existing folder
    are kept. Returns the folder."""
    folder = Path(folder)
    if (folder / "camera.json").exists() and not overwrite:
        raise FrameError(f"{folder}: already holds a recording (camera.json); "
                         "pass overwrite=True to replace it")
    make_folder(folder.parent, error=FrameError, what="recording's parent folder")
    tmp = folder.with_name(f".{folder.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
    try:
        make_folder(tmp, error=FrameError, what="temporary recording folder")
        _write_frames(tmp, camera, background, frames)
        _swap_in(tmp, folder)
    except OSError as exc:
        raise FrameError(f"cannot write the recording: {os_error_text(exc, folder)}") from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return folder


def _write_frames(folder: Path, camera: Camera, background: Frame,
                  frames: Iterable[Frame]) -> None:
    validate_frame(background, camera, "background")
    write_frame(folder, "background", background)
    times = []
    for i, frame in enumerate(frames):
        validate_frame(frame, camera, f"frame {i}")
        write_frame(folder, f"{i:06d}", frame)
        times.append(float(frame.time))
    write_atomic(folder / "times.txt", "".join(f"{t:.6f}\n" for t in times), error=FrameError)
    camera.save(folder / "camera.json")


def _is_recording_file(name: str) -> bool:
    return bool(_NAME.match(name)) or name in ("times.txt", "camera.json",
                                               "background.color.png", "background.depth.png")


def _swap_in(new: Path, folder: Path) -> None:
    """Rename the complete folder ``new`` to ``folder``. An existing folder is renamed
    aside first; its files that are not part of a recording then move into the new one
    (on a failure they stay in the aside folder, never deleted)."""
    if not folder.is_dir():
        os.rename(new, folder)
        return
    old = folder.with_name(f"{new.name}.old")
    os.rename(folder, old)
    os.rename(new, folder)
    for path in old.iterdir():
        if not _is_recording_file(path.name):
            os.rename(path, folder / path.name)
    shutil.rmtree(old, ignore_errors=True)


def _times(folder: Path, n: int, camera: Camera) -> list[float]:
    path = folder / "times.txt"
    fps = camera.extra.get("fps", DEFAULT_FPS)
    ok = isinstance(fps, (int, float)) and not isinstance(fps, bool) and 0 < fps < MAX_FPS
    default = [i / float(fps) if ok else float(i) for i in range(n)]
    if not path.exists() and not path.is_symlink():
        return default
    text = read_bounded(path, limit=MAX_TIMES_BYTES, error=FrameError, what="times file")
    times = []
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        word = line.strip().decode("ascii", "replace")
        try:
            value = float(word)
        except ValueError:
            raise FrameError(f"{path}:{number}: expected one number (seconds) a line, got "
                             f"{word[:40]!r}") from None
        if not math.isfinite(value):
            raise FrameError(f"{path}:{number}: {word[:40]!r} is not a finite time [s]")
        times.append(value)
    if len(times) != n:
        raise FrameError(f"{path}: has {len(times)} times for {n} frames; one time [s] a "
                         "frame is needed")
    return times


def _read_png(path: Path, camera: Camera | None = None) -> np.ndarray:
    """Decode a PNG. Its structure is checked first -- file size, signature, size against
    MAX_PIXELS and the camera (a huge image is refused before it is decoded), every
    chunk's CRC, the end chunk -- so a truncated, corrupted or hostile file is one clear
    FrameError, not a libpng message; the decoded image must have the header's size."""
    data = read_bounded(path, limit=MAX_PNG_BYTES, error=FrameError, what="PNG image")
    head = data[:24]
    if len(head) < 24 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        raise FrameError(f"{path}: not a readable PNG image")
    width, height = int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")
    if width * height > MAX_PIXELS or max(width, height) > MAX_SIDE:
        raise FrameError(f"{path}: a {width}x{height} image is more than the maximum of "
                         f"{MAX_PIXELS} pixels ({MAX_SIDE} a side)")
    if camera is not None and (width, height) != (camera.width, camera.height):
        raise FrameError(f"{path}: image is {width}x{height} but camera.json says "
                         f"{camera.width}x{camera.height}")
    problem = _png_chunks_problem(data)
    if problem:
        raise FrameError(f"{path}: damaged PNG ({problem})")
    with native_stderr():  # libpng's warnings (e.g. a bad colour profile) are not ours
        img = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_UNCHANGED)
    if img is None:
        raise FrameError(f"{path}: not a readable PNG image")
    if img.shape[:2] != (height, width):
        raise FrameError(f"{path}: decoded to {img.shape[1]}x{img.shape[0]} but its header "
                         f"says {width}x{height}")
    return img


def _png_chunks_problem(data: bytes) -> str:
    pos = 8
    while pos + 12 <= len(data):
        length = int.from_bytes(data[pos:pos + 4], "big")
        end = pos + 12 + length
        if end > len(data):
            return "truncated"
        kind = data[pos + 4:pos + 8]
        if zlib.crc32(data[pos + 4:end - 4]) != int.from_bytes(data[end - 4:end], "big"):
            return f"CRC mismatch in chunk {kind.decode('latin-1')!r}"
        if kind == b"IEND":
            return ""
        pos = end
    return "truncated"


def _write_png(path: Path, image: np.ndarray) -> None:
    ok, buf = cv2.imencode(".png", image)
    if not ok:
        raise FrameError(f"{path}: OpenCV could not encode the image")
    write_atomic(path, buf.tobytes(), error=FrameError)


def _describe(img: np.ndarray) -> str:
    channels = 1 if img.ndim == 2 else img.shape[2]
    bits = img.dtype.itemsize * 8
    return f"{bits}-bit, {channels} channel(s), {img.shape[1]}x{img.shape[0]}"
