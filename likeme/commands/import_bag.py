"""``likeme import-bag BAG --color TOPIC --depth TOPIC --info TOPIC (--pose FILE | --tf
FRAME) -o FOLDER``: a ROS bag's RGB-D camera topics as a recorded-frame folder that
``likeme watch`` reads."""

from __future__ import annotations

import argparse

from likeme.base.errors import DataError
from likeme.io.bag_import import DEFAULT_MAX_SKEW, import_bag

__all__ = ["HELP", "add_arguments", "run"]

HELP = "turn a ROS 2 (or ROS 1) bag's colour, depth and CameraInfo topics into a frame folder"


def _number(text: str, what: str, *, positive: bool = False) -> float:
    try:
        x = float(text)
    except ValueError:
        raise DataError(f"{what} must be a number, got {text!r}") from None
    if not (x > 0 if positive else x >= 0) or x != x or x == float("inf"):
        raise DataError(f"{what} must be a finite number {'> 0' if positive else '>= 0'}, "
                        f"got {text!r}")
    return x


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("bag", metavar="BAG",
                        help="a rosbag2 folder (sqlite3 or MCAP) or a ROS 1 .bag file")
    parser.add_argument("--color", metavar="TOPIC", required=True,
                        help="sensor_msgs/Image topic, rgb8 or bgr8")
    parser.add_argument("--depth", metavar="TOPIC", required=True,
                        help="sensor_msgs/Image topic registered to the colour image: 16UC1 "
                             "(mm) or 32FC1 (m)")
    parser.add_argument("--info", metavar="TOPIC", required=True,
                        help="sensor_msgs/CameraInfo topic of the colour camera")
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--pose", metavar="FILE",
                       help="the camera's pose in the table frame: a camera.json (its "
                            "table_radius, max_objects and skin are kept) or a JSON 4x4 "
                            "camera-to-table matrix (OpenCV camera axes, metres)")
    where.add_argument("--tf", metavar="TABLE_FRAME",
                       help="take the pose from the bag's /tf_static: the chain from this "
                            "frame to the image's optical frame")
    parser.add_argument("--background-at", metavar="SECONDS", default=None,
                        help="the empty-table pair nearest this time after the first frame "
                             "(default: the first pair)")
    parser.add_argument("--max-skew", metavar="SECONDS", default=str(DEFAULT_MAX_SKEW),
                        help=f"largest colour/depth stamp difference of a pair (default "
                             f"{DEFAULT_MAX_SKEW})")
    parser.add_argument("--table-radius", metavar="M", default=None,
                        help="table radius [m] when --pose is a matrix or --tf (default 0.6)")
    parser.add_argument("--max-objects", metavar="N", type=int, default=3,
                        help="most objects on the table (default 3)")
    parser.add_argument("-o", "--output", metavar="FOLDER", required=True,
                        help="new folder to write (written under a temporary name, then "
                             "renamed)")


def run(args: argparse.Namespace) -> int:
    background_at = (None if args.background_at is None
                     else _number(args.background_at, "--background-at"))
    radius = 0.6 if args.table_radius is None else _number(args.table_radius, "--table-radius",
                                                          positive=True)
    result = import_bag(args.bag, args.output, color=args.color, depth=args.depth,
                        info=args.info, pose=args.pose, tf=args.tf, background_at=background_at,
                        table_radius=radius, max_objects=args.max_objects,
                        max_skew=_number(args.max_skew, "--max-skew"))
    print(f"imported {args.bag}: {result.frames} frames over {result.duration:.3f} s, background "
          f"frame {result.background}; unpaired: {result.unpaired_color} colour, "
          f"{result.unpaired_depth} depth")
    print(f"wrote {result.folder}")
    return 0
