"""How much of the table each arm hides from the overhead camera, at home and observing.

For every arm (``--arms``, default all of ``likeme.world.arms``): the empty table, the
camera without noise; counts the table-top pixels whose depth changes when the arm is
drawn, with the arm at home and in its observe posture (``Arm.observe_q``, the posture
the camera sees it in).

    .venv/bin/python benchmarks/arm_views.py [--arms panda jaco] [--width 640 --height 480]
"""

from __future__ import annotations

import argparse

import numpy as np

from likeme.world import Tabletop, layout
from likeme.world.arms import ARM_NAMES
from likeme.world.camera import Kinect


def table_pixels(camera) -> np.ndarray:
    """(H, W): the pixels whose ray meets the table plane within the table's radius."""
    v, u = np.mgrid[0:camera.height, 0:camera.width]
    rays = np.stack([(u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy,
                     np.ones(u.shape)], axis=-1) @ camera.camera_to_table[:3, :3].T
    origin = camera.camera_to_table[:3, 3]
    hit = origin[:2] + rays[..., :2] * (-origin[2] / rays[..., 2:3])
    return np.hypot(hit[..., 0], hit[..., 1]) < camera.table_radius


def hidden(arm: str, *, width: int, height: int) -> tuple[int, int, int]:
    """(table pixels hidden at home, hidden observing, table pixels in view)."""
    table = Tabletop(arm=arm, noise=False, width=width, height=height)
    table.reset({}, seed=0)
    rng = np.random.default_rng(0)
    as_it_is = Kinect(table.model, width=width, height=height, noise=False,
                      table_radius=table.camera.table_radius)   # the arm at home
    empty = as_it_is.render(table.data, rng=rng, hide_groups=(layout.GROUP_ARM,)).depth
    home = as_it_is.render(table.data, rng=rng).depth
    on_table = table_pixels(as_it_is.camera)
    seen = table.observe().depth
    as_it_is.close()
    table.close()
    return (int((on_table & (home != empty)).sum()), int((on_table & (seen != empty)).sum()),
            int(on_table.sum()))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("--arms", nargs="+", default=list(ARM_NAMES), metavar="ARM")
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=480)
    args = ap.parse_args()
    print(f"{'arm':8} {'hidden at home':>15} {'hidden observing':>17} {'table pixels':>13}")
    for arm in args.arms:
        at_home, observing, total = hidden(arm, width=args.width, height=args.height)
        print(f"{arm:8} {at_home:15d} {observing:17d} {total:13d}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
