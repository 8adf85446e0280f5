"""Writing small camera bags with rosbags itself (rosbag2 sqlite3 / MCAP, ROS 1) for the
import tests."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Writer2
from rosbags.typesys import Stores, get_typestore
from scipy.spatial.transform import Rotation

COLOR, DEPTH, INFO = "/camera/color/image_raw", "/camera/depth/image_raw", "/camera/color/info"
OPTICAL = "camera_color_optical_frame"
T0 = 1_700_000_000 * 10**9  # [ns] the first stamp


def _make(ts, name, **kw):
    cls = ts.types[name]
    fields = cls.__dataclass_fields__
    return cls(**{k: v for k, v in kw.items() if k in fields},
               **({"seq": 0} if "seq" in fields and "seq" not in kw else {}))


def _header(ts, t_ns, frame=OPTICAL):
    stamp = _make(ts, "builtin_interfaces/msg/Time", sec=t_ns // 10**9, nanosec=t_ns % 10**9)
    return _make(ts, "std_msgs/msg/Header", stamp=stamp, frame_id=frame)


def image(ts, t_ns, arr, encoding):
    arr = np.ascontiguousarray(arr)
    h, w = arr.shape[:2]
    return _make(ts, "sensor_msgs/msg/Image", header=_header(ts, t_ns), height=h, width=w,
                 encoding=encoding, is_bigendian=0, step=arr.strides[0],
                 data=np.frombuffer(arr.tobytes(), np.uint8))


def info(ts, t_ns, camera):
    k = np.array([camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1], float)
    p = np.array([camera.fx, 0, camera.cx, 0, 0, camera.fy, camera.cy, 0, 0, 0, 1, 0], float)
    roi = _make(ts, "sensor_msgs/msg/RegionOfInterest", x_offset=0, y_offset=0, height=0,
                width=0, do_rectify=False)
    kw = {"d": np.zeros(5), "k": k, "r": np.eye(3).ravel(), "p": p}
    if "K" in ts.types["sensor_msgs/msg/CameraInfo"].__dataclass_fields__:
        kw = {key.upper(): v for key, v in kw.items()}
    return _make(ts, "sensor_msgs/msg/CameraInfo", header=_header(ts, t_ns), height=camera.height,
                 width=camera.width, distortion_model="plumb_bob", binning_x=0, binning_y=0,
                 roi=roi, **kw)


def tf_static(ts, t_ns, chain):
    """chain: [(parent, child, 4x4 pose of child in parent), ...]."""
    out = []
    for parent, child, m in chain:
        x, y, z, w = Rotation.from_matrix(m[:3, :3]).as_quat()
        tr = _make(ts, "geometry_msgs/msg/Transform",
                   translation=_make(ts, "geometry_msgs/msg/Vector3", x=m[0, 3], y=m[1, 3],
                                     z=m[2, 3]),
                   rotation=_make(ts, "geometry_msgs/msg/Quaternion", x=x, y=y, z=z, w=w))
        out.append(_make(ts, "geometry_msgs/msg/TransformStamped",
                         header=_header(ts, t_ns, parent), child_frame_id=child, transform=tr))
    return _make(ts, "tf2_msgs/msg/TFMessage", transforms=out)


def write_bag(path: Path, camera, background, frames, *, storage: str = "sqlite3",
              color_encoding: str = "rgb8", depth_encoding: str = "16UC1",
              depth_offset_ns: int = 0, with_info: bool = True, tf_chain=None,
              period_ns: int = 66_666_667) -> Path:
    """A bag with the background then ``frames`` on COLOR and DEPTH (depth stamped
    ``depth_offset_ns`` later), CameraInfo on INFO, optionally /tf_static."""
    ros1 = storage == "ros1"
    ts = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_HUMBLE)
    if ros1:
        writer = Writer1(path.with_suffix(".bag"))
        ser = ts.serialize_ros1
    else:
        plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
        writer = Writer2(path, version=9, storage_plugin=plugin)
        ser = ts.serialize_cdr
    img, inf = "sensor_msgs/msg/Image", "sensor_msgs/msg/CameraInfo"
    with writer:
        c = writer.add_connection(COLOR, img, typestore=ts)
        d = writer.add_connection(DEPTH, img, typestore=ts)
        i = writer.add_connection(INFO, inf, typestore=ts)
        if tf_chain is not None:
            tfc = writer.add_connection("/tf_static", "tf2_msgs/msg/TFMessage", typestore=ts)
            writer.write(tfc, T0, ser(tf_static(ts, T0, tf_chain), "tf2_msgs/msg/TFMessage"))
        if with_info:
            writer.write(i, T0, ser(info(ts, T0, camera), inf))
        for n, frame in enumerate([background, *frames]):
            t = T0 + n * period_ns
            color = frame.color[..., ::-1] if color_encoding == "bgr8" else frame.color
            depth = (frame.depth.astype(np.float32) / 1000.0 if depth_encoding == "32FC1"
                     else frame.depth)
            writer.write(c, t, ser(image(ts, t, color, color_encoding), img))
            writer.write(d, t + depth_offset_ns,
                         ser(image(ts, t + depth_offset_ns, depth, depth_encoding), img))
    return path.with_suffix(".bag") if ros1 else path
