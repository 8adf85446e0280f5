"""A ROS bag's camera topics as a recorded-frame folder (likeme.perception.recording).

Colour and depth images are paired by their header stamps (nearest in time, at most
``max_skew`` apart, each image used once, in time order); a frame's time is its colour
stamp minus the first pair's. The background is the first pair, or the pair nearest
``background_at`` seconds. The folder is written under a temporary name beside ``out`` and
renamed when complete, so a failure leaves nothing behind. Memory holds the images of the
pairs not yet written (a few), never the bag.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from likeme.base.errors import CameraError
from likeme.base.files import load_json, read_bounded, write_atomic
from likeme.io.folders import atomic_folder
from likeme.io.rosbag import (
    IMAGE,
    BagError,
    BagReader,
    camera_info,
    decode_color,
    decode_depth,
    open_bag,
    stamp_ns,
    static_transform,
    topic_connections,
)
from likeme.perception.frames import MAX_CAMERA_BYTES, Camera, Frame
from likeme.perception.recording import load_recording, write_frame

__all__ = ["BagImport", "import_bag", "DEFAULT_MAX_SKEW"]

DEFAULT_MAX_SKEW = 0.02  # [s] colour/depth stamps further apart are not a pair (< 1/30 s)
NS = 1_000_000_000


@dataclass(frozen=True)
class BagImport:
    """What an import wrote: the ``folder``, its number of ``frames``, the ``background``
    frame index, colour and depth images left unpaired, and the ``duration`` [s]."""

    folder: Path
    frames: int
    background: int
    unpaired_color: int
    unpaired_depth: int
    duration: float


def _stamps(bag: BagReader, conns: list[Any], topic: str, decode: Any) -> list[int]:
    """Stamps [ns] of the images on ``topic`` in bag order; every encoding checked now,
    so that nothing is written for a bag that would fail half-way."""
    out, checked = [], set()
    for _, t, msg in bag.messages(conns):
        layout = (msg.encoding, msg.width, msg.height, msg.step)
        if layout not in checked:  # decode the first image of every layout
            decode(msg, f"{bag.path}: topic {topic!r}")
            checked.add(layout)
        out.append(stamp_ns(msg, t))
    if not out:
        raise BagError(f"{bag.path}: no images on topic {topic!r}")
    return out


def _pairs(color: list[int], depth: list[int], max_skew_ns: int) -> list[tuple[int, int]]:
    """(colour message, depth message) index pairs: nearest stamps, one to one, increasing."""
    d_order = sorted(range(len(depth)), key=lambda j: depth[j])
    d_sorted = [depth[j] for j in d_order]
    pairs, last = [], -1
    for i in sorted(range(len(color)), key=lambda i: color[i]):
        k = bisect.bisect_left(d_sorted, color[i])
        near = [j for j in (k - 1, k) if last < j < len(d_sorted)]
        if not near:
            continue
        j = min(near, key=lambda j: abs(d_sorted[j] - color[i]))
        if abs(d_sorted[j] - color[i]) <= max_skew_ns:
            pairs.append((i, d_order[j]))
            last = j
    return pairs


def _pose(bag: BagReader, pose: str | Path | None, tf: str | None,
          frame_id: str) -> tuple[np.ndarray, dict[str, Any]]:
    """camera_to_table and the camera.json keys to keep, from --pose or --tf."""
    if tf is not None:
        return static_transform(bag, tf, frame_id), {}
    path = Path(str(pose))
    what = "pose file (--pose: a camera.json or a JSON 4x4 camera-to-table matrix)"
    raw = read_bounded(path, limit=MAX_CAMERA_BYTES, error=CameraError, what=what)
    data = load_json(raw, where=f"{path}: --pose", error=CameraError)
    if isinstance(data, dict):
        cam = Camera.from_json(data, where=str(path))
        keep = {k: v for k, v in cam.to_json().items()
                if k not in ("width", "height", "fx", "fy", "cx", "cy", "camera_to_table")}
        return cam.camera_to_table, keep
    return Camera.from_json({"width": 1, "height": 1, "fx": 1, "fy": 1, "cx": 0, "cy": 0,
                             "table_radius": 1, "max_objects": 1, "camera_to_table": data},
                            where=str(path)).camera_to_table, {}


def _camera(info: dict[str, Any], pose: np.ndarray, keep: dict[str, Any], *,
            table_radius: float, max_objects: int, info_topic: str) -> Camera:
    data = {"table_radius": table_radius, "max_objects": max_objects, **keep}
    data.update({k: info[k] for k in ("width", "height", "fx", "fy", "cx", "cy")},
                camera_to_table=pose.tolist(),
                ros={"camera_info": info_topic, "frame_id": info["frame_id"],
                     "distortion_model": info["distortion_model"],
                     "distortion": info["distortion"]})
    return Camera.from_json(data, where=f"CameraInfo on {info_topic!r}")


def _write_frames(bag: BagReader, tmp: Path, topics: tuple[str, str], conns: list[Any],
                  pairs: list[tuple[int, int]], times: list[float], background: int,
                  camera: Camera) -> None:
    """One pass over the bag: decode the paired images, write each pair in order."""
    color_topic, depth_topic = topics
    want_c = {i: k for k, (i, _) in enumerate(pairs)}
    want_d = {j: k for k, (_, j) in enumerate(pairs)}
    seen = {color_topic: -1, depth_topic: -1}
    held: dict[int, dict[str, np.ndarray]] = {}
    nxt = 0
    for conn, _, msg in bag.messages(conns):
        seen[conn.topic] += 1
        n, where = seen[conn.topic], f"{bag.path}: topic {conn.topic!r}"
        if conn.topic == color_topic and n in want_c:
            held.setdefault(want_c[n], {})["color"] = decode_color(msg, where)
        elif conn.topic == depth_topic and n in want_d:
            held.setdefault(want_d[n], {})["depth"] = decode_depth(msg, where)
        while len(held.get(nxt, ())) == 2:
            img = held.pop(nxt)
            for part, arr in img.items():
                if arr.shape[:2] != (camera.height, camera.width):
                    topic = color_topic if part == "color" else depth_topic
                    raise BagError(f"{bag.path}: topic {topic!r}: image is {arr.shape[1]}x"
                                   f"{arr.shape[0]} but CameraInfo says "
                                   f"{camera.width}x{camera.height}")
            frame = Frame(color=img["color"], depth=img["depth"], time=times[nxt])
            write_frame(tmp, f"{nxt:06d}", frame)
            if nxt == background:
                write_frame(tmp, "background", frame)
            nxt += 1


def _import(bag: BagReader, tmp: Path, *, color: str, depth: str, info: str,
            pose: str | Path | None, tf: str | None, background_at: float | None,
            table_radius: float, max_objects: int, max_skew: float) -> BagImport:
    c_conns = topic_connections(bag, color, IMAGE, "--color")
    d_conns = topic_connections(bag, depth, IMAGE, "--depth")
    cam_info = camera_info(bag, info)
    c_st = _stamps(bag, c_conns, color, decode_color)
    d_st = _stamps(bag, d_conns, depth, decode_depth)
    pairs = _pairs(c_st, d_st, int(round(max_skew * NS)))
    if not pairs:
        span = [f"{min(s) / NS:.3f}-{max(s) / NS:.3f} s" for s in (c_st, d_st)]
        raise BagError(f"{bag.path}: colour on {color!r} ({span[0]}) and depth on {depth!r} "
                       f"({span[1]}) never overlap within {max_skew:g} s")
    t0 = c_st[pairs[0][0]]
    times = [(c_st[i] - t0) / NS for i, _ in pairs]
    background = 0 if background_at is None else int(np.argmin(
        np.abs(np.asarray(times) - float(background_at))))
    c2t, keep = _pose(bag, pose, tf, cam_info["frame_id"])
    camera = _camera(cam_info, c2t, keep, table_radius=table_radius, max_objects=max_objects,
                     info_topic=info)
    _write_frames(bag, tmp, (color, depth), c_conns + d_conns, pairs, times, background,
                  camera)
    write_atomic(tmp / "times.txt", "".join(f"{t:.9f}\n" for t in times), error=BagError)
    camera.save(tmp / "camera.json")
    load_recording(tmp)  # the folder perception will read is complete and consistent
    return BagImport(folder=tmp, frames=len(pairs), background=background,
                     unpaired_color=len(c_st) - len(pairs), unpaired_depth=len(d_st) - len(pairs),
                     duration=times[-1])


def import_bag(bag: str | Path, out: str | Path, *, color: str, depth: str, info: str,
               pose: str | Path | None = None, tf: str | None = None,
               background_at: float | None = None, table_radius: float = 0.6,
               max_objects: int = 3, max_skew: float = DEFAULT_MAX_SKEW) -> BagImport:
    """Import ``bag`` into the new folder ``out``; the camera pose from ``pose`` (a
    camera.json, whose table_radius/max_objects/skin are kept, or a JSON 4x4 matrix) or
    from the bag's /tf_static with ``tf`` = the table frame. Raises BagError (naming bag
    and topic), CameraError or FrameError; on any failure nothing is left at ``out``."""
    if (pose is None) == (tf is None):
        raise BagError("give exactly one of --pose FILE and --tf TABLE_FRAME")
    with atomic_folder(out, error=BagError, what="import") as tmp, open_bag(bag) as reader:
        result = _import(reader, tmp, color=color, depth=depth, info=info, pose=pose, tf=tf,
                         background_at=background_at, table_radius=table_radius,
                         max_objects=max_objects, max_skew=max_skew)
    return BagImport(**{**result.__dict__, "folder": out})

