"""Sources for `make interop`: two recorded demonstrations (procedural RGB-D frames) and a
small exploration log, in the folder given.

    .venv/bin/python examples/interop/lerobot_sources.py interop-out
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from likeme.perception import look_at, save_recording
from likeme.perception.synthetic import Ellipsoid, demonstration, render

PEAR = Ellipsoid((0.05, 0.28, 0.03), (0.05, 0.03, 0.03), (120, 180, 60), yaw=0.5)
TRIALS = [("pear", "left", "push_right", "right"), ("lemon", "right", "place_left", "left"),
          ("chicken", "left", "push_off_table", "off_table")]


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    cam = look_at((-0.5, 0.0, 1.5), (0.0, 0.0, 0.0), up=(1, 0, 0), width=320, height=240,
                  fx=262.5, fy=262.5)
    background = render(cam, rng=np.random.default_rng(1))
    for name, target, motion, seed in (("demo-push", (0.05, -0.28), "push", 3),
                                       ("demo-place", (0.05, 0.9), "place", 4)):
        frames = demonstration(cam, (PEAR,), mover=0, target=target, lifted=motion == "place",
                               rng=np.random.default_rng(seed))
        save_recording(out / name, cam, background, frames, overwrite=True)
    (out / "explore.jsonl").write_text("".join(
        json.dumps({"kind": k, "state": s, "action": a, "next_state": n}) + "\n"
        for k, s, a, n in TRIALS))
    print(f"wrote {out}/demo-push, {out}/demo-place, {out}/explore.jsonl")


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "interop-out"))
