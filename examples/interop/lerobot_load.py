"""Load likeme's LeRobot exports with LeRobot's own LeRobotDataset (run in the separate
environment `make interop` makes; it does not import likeme) and read every frame.

    .venv-interop/bin/python examples/interop/lerobot_load.py DATASET...
"""

from __future__ import annotations

import sys
from pathlib import Path

from lerobot.datasets.lerobot_dataset import LeRobotDataset


def check(root: Path) -> None:
    # pyav: LeRobot's own PyAV decoder (torchcodec, its default, needs a system FFmpeg)
    ds = LeRobotDataset(repo_id=f"likeme/{root.name}", root=root, video_backend="pyav")
    shapes = {k: tuple(getattr(v, "shape", ())) for k, v in ds[0].items()}
    for i in range(len(ds)):  # decodes every video frame at its timestamp
        item = ds[i]
    print(f"{root}: LeRobotDataset loaded {ds.num_episodes} episodes, {len(ds)} frames, "
          f"fps {ds.fps}, tasks {list(ds.meta.tasks.index)}; last frame's task "
          f"{item['task']!r}; features {shapes}")


if __name__ == "__main__":
    for arg in sys.argv[1:]:
        check(Path(arg))
