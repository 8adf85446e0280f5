"""Reading camera topics from ROS bags with ``rosbags`` (pure Python, no ROS installation):
rosbag2 folders (sqlite3 or MCAP storage) and ROS 1 ``.bag`` files.

Images are ``sensor_msgs/msg/Image``: colour ``rgb8`` / ``bgr8``; depth ``16UC1`` / ``mono16``
in millimetres or ``32FC1`` in metres. Intrinsics come from ``sensor_msgs/msg/CameraInfo``,
static transforms from ``tf2_msgs/msg/TFMessage`` on ``/tf_static``. Every problem is a
BagError naming the bag and the topic.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from likeme.base.errors import LikemeError
from likeme.base.extras import require
from likeme.io.ros1_check import check_ros1_lengths
from likeme.perception.frames import MAX_SIDE

__all__ = ["BagError", "open_bag", "topic_connections", "stamp_ns", "decode_color",
           "decode_depth", "camera_info", "static_transform", "IMAGE", "CAMERA_INFO",
           "COLOR_ENCODINGS", "DEPTH_ENCODINGS", "TF_STATIC"]

IMAGE = "sensor_msgs/msg/Image"
CAMERA_INFO = "sensor_msgs/msg/CameraInfo"
TF_MESSAGE = "tf2_msgs/msg/TFMessage"
TF_STATIC = "/tf_static"
COLOR_ENCODINGS = ("rgb8", "bgr8")
DEPTH_ENCODINGS = ("16UC1", "mono16", "32FC1")
MM_PER_M = 1000.0
MAX_DEPTH_MM = 65535  # the largest 16-bit reading; farther (or invalid) depth becomes 0 = none


class BagError(LikemeError, ValueError):
    """A bag that cannot be imported: missing topic, wrong type, unsupported encoding, ..."""


@dataclass(frozen=True)
class BagReader:
    """An open bag: the rosbags reader and the bag's path (for messages)."""

    reader: Any
    path: Path

    def messages(self, connections: list[Any]) -> Iterator[tuple[Any, int, Any]]:
        """(connection, log time [ns], deserialized message) in bag order."""
        for conn, t, raw in self.reader.messages(connections=connections):
            yield conn, t, self.reader.deserialize(raw, conn.msgtype)


@contextmanager
def open_bag(path: str | Path) -> Iterator[BagReader]:
    """Open a rosbag2 folder or a ROS 1 ``.bag`` file; BagError if it cannot be read."""
    require("rosbags", extra="ros", what="importing a ROS bag")
    from rosbags.highlevel import AnyReader, AnyReaderError
    from rosbags.typesys import Stores, get_typestore

    path = Path(path)
    if not path.exists():
        raise BagError(f"{path}: no such bag (a rosbag2 folder or a ROS 1 .bag file)")
    store = Stores.ROS1_NOETIC if path.suffix == ".bag" else Stores.ROS2_HUMBLE
    try:
        problem = check_ros1_lengths(path) if path.is_file() else None
    except OSError as exc:
        raise BagError(f"{path}: cannot read the bag ({exc.strerror or exc})") from None
    if problem:
        raise BagError(f"{path}: damaged bag ({problem})")
    try:
        reader = AnyReader([path], default_typestore=get_typestore(store))
        reader.open()
    except (AnyReaderError, OSError, ValueError, KeyError) as exc:
        raise BagError(f"{path}: cannot read the bag ({_one_line(exc)})") from None
    except Exception as exc:  # noqa: BLE001 -- a damaged bag's metadata (YAML, SQL, MCAP)
        raise BagError(f"{path}: damaged bag ({type(exc).__name__}: {_one_line(exc)})") from None
    try:
        yield BagReader(reader, path)
    finally:
        reader.close()


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split())[:300]


def topic_connections(bag: BagReader, topic: str, msgtype: str, role: str) -> list[Any]:
    """The connections of ``topic``, which must carry ``msgtype``; ``role`` (e.g. "--color")
    names the option in errors."""
    conns = [c for c in bag.reader.connections if c.topic == topic]
    if not conns:
        topics = sorted({c.topic for c in bag.reader.connections})
        raise BagError(f"{bag.path}: no topic {topic!r} ({role}); topics in the bag: "
                       f"{', '.join(topics) or '(none)'}")
    bad = sorted({c.msgtype for c in conns if c.msgtype != msgtype})
    if bad:
        raise BagError(f"{bag.path}: topic {topic!r} ({role}) carries {bad[0]}, expected "
                       f"{msgtype}")
    return conns


def stamp_ns(msg: Any, log_time: int) -> int:
    """The header stamp [ns], or the bag's log time when the stamp is zero (unset)."""
    s = msg.header.stamp
    ns = int(s.sec) * 1_000_000_000 + int(s.nanosec)
    return ns if ns > 0 else int(log_time)


def _pixels(msg: Any, dtype: np.dtype, channels: int, where: str) -> np.ndarray:
    h, w, step = int(msg.height), int(msg.width), int(msg.step)
    if not (0 < h <= MAX_SIDE and 0 < w <= MAX_SIDE):
        raise BagError(f"{where}: image is {w}x{h}; sides must be 1..{MAX_SIDE}")
    row = w * channels * dtype.itemsize
    data = np.asarray(msg.data, dtype=np.uint8)
    if step < row or data.size < step * h:
        raise BagError(f"{where}: image data too short ({data.size} bytes for {w}x{h}, "
                       f"step {step})")
    rows = data[: step * h].reshape(h, step)[:, :row]
    order: Literal[">", "<"] = ">" if msg.is_bigendian else "<"
    img = np.ascontiguousarray(rows).view(dtype.newbyteorder(order))
    return img.reshape(h, w, channels) if channels > 1 else img.reshape(h, w)


def decode_color(msg: Any, where: str) -> np.ndarray:
    """(H, W, 3) uint8 RGB from an rgb8 / bgr8 Image."""
    enc = msg.encoding
    if enc not in COLOR_ENCODINGS:
        raise BagError(f"{where}: unsupported colour encoding {enc!r}; supported: "
                       f"{', '.join(COLOR_ENCODINGS)}")
    img = _pixels(msg, np.dtype(np.uint8), 3, where)
    return np.ascontiguousarray(img[..., ::-1] if enc == "bgr8" else img)


def decode_depth(msg: Any, where: str) -> np.ndarray:
    """(H, W) uint16 millimetres (0 = no reading) from a 16UC1/mono16 [mm] or 32FC1 [m] Image."""
    enc = msg.encoding
    if enc not in DEPTH_ENCODINGS:
        raise BagError(f"{where}: unsupported depth encoding {enc!r}; supported: "
                       f"{', '.join(DEPTH_ENCODINGS)}")
    if enc == "32FC1":
        m = _pixels(msg, np.dtype(np.float32), 1, where).astype(np.float64)
        mm = np.rint(np.where(np.isfinite(m), m, 0.0) * MM_PER_M)
        return np.where((mm > 0) & (mm <= MAX_DEPTH_MM), mm, 0).astype(np.uint16)
    return _pixels(msg, np.dtype(np.uint16), 1, where).astype(np.uint16)


def camera_info(bag: BagReader, topic: str) -> dict[str, Any]:
    """The first CameraInfo on ``topic``: width, height, fx, fy, cx, cy (K), the distortion
    model and coefficients, and the optical frame id."""
    conns = topic_connections(bag, topic, CAMERA_INFO, "--info")
    for _, _, msg in bag.messages(conns):
        k = np.asarray(msg.k if hasattr(msg, "k") else msg.K, dtype=float)  # ROS 2 / ROS 1
        d = np.asarray(msg.d if hasattr(msg, "d") else msg.D, dtype=float)
        if k.size != 9 or not np.all(np.isfinite(k)) or k[0] <= 0 or k[4] <= 0:
            raise BagError(f"{bag.path}: topic {topic!r}: CameraInfo K is not a valid "
                           f"intrinsic matrix: {k.tolist()}")
        return {"width": int(msg.width), "height": int(msg.height), "fx": float(k[0]),
                "fy": float(k[4]), "cx": float(k[2]), "cy": float(k[5]),
                "distortion_model": str(msg.distortion_model),
                "distortion": [float(x) for x in d], "frame_id": _frame(msg.header.frame_id)}
    raise BagError(f"{bag.path}: no CameraInfo message on topic {topic!r} (--info)")


def _frame(name: str) -> str:
    return str(name).lstrip("/")


def _matrix(tr: Any) -> np.ndarray:
    """4x4 from a geometry_msgs/Transform (translation, unit quaternion x y z w)."""
    q = np.array([tr.rotation.x, tr.rotation.y, tr.rotation.z, tr.rotation.w], dtype=float)
    x, y, z, w = q / np.linalg.norm(q)
    m = np.eye(4)
    m[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                 [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                 [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    m[:3, 3] = [tr.translation.x, tr.translation.y, tr.translation.z]
    return m


def static_transform(bag: BagReader, target: str, source: str) -> np.ndarray:
    """The 4x4 pose of frame ``source`` in frame ``target`` from the bag's /tf_static
    (chains of transforms, either direction)."""
    conns = topic_connections(bag, TF_STATIC, TF_MESSAGE, "--tf")
    edges: dict[str, list[tuple[str, np.ndarray]]] = {}
    for _, _, msg in bag.messages(conns):
        for t in msg.transforms:
            parent, child = _frame(t.header.frame_id), _frame(t.child_frame_id)
            m = _matrix(t.transform)
            edges.setdefault(parent, []).append((child, m))
            edges.setdefault(child, []).append((parent, np.linalg.inv(m)))
    target, source = _frame(target), _frame(source)
    poses, todo = {target: np.eye(4)}, [target]
    while todo:  # breadth-first from the target frame: poses[f] = pose of f in target
        frame = todo.pop(0)
        for nxt, m in edges.get(frame, ()):
            if nxt not in poses:
                poses[nxt] = poses[frame] @ m
                todo.append(nxt)
    if source not in poses:
        raise BagError(f"{bag.path}: topic {TF_STATIC!r}: no chain of static transforms from "
                       f"{target!r} to the camera frame {source!r}; frames: "
                       f"{', '.join(sorted(edges)) or '(none)'}")
    return poses[source]
