"""Scene and pose files that never end (/dev/zero), FIFOs, 4300+-digit integers and NaN
poses are one line naming the file, at once: no hang, no traceback, no huge read."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

from likeme.base.errors import CameraError, DataError
from likeme.core import Domain
from likeme.core.tidying.scene import Scene
from likeme.perception.frames import Camera

DOM = Domain.default()


@pytest.fixture
def fifo(tmp_path):
    path = tmp_path / "fifo.json"
    os.mkfifo(path)  # no writer: reading it would block forever
    return path


@pytest.mark.parametrize("special", ["/dev/zero", "fifo"])
def test_a_scene_that_is_no_regular_file_is_refused_at_once(special, fifo):
    path = fifo if special == "fifo" else special
    with pytest.raises(DataError, match=rf"{path}: is not a regular file; expected a scene"):
        Scene.read(path, DOM)


def test_a_scene_with_a_huge_integer_is_one_line(tmp_path):
    path = tmp_path / "scene.json"
    path.write_text('{"objects": [{"name": "a", "kind": "pear", "initial": ' + "9" * 5000
                    + "}]}")
    with pytest.raises(DataError, match=r"scene\.json: not valid JSON \(Exceeds the limit"):
        Scene.read(path, DOM)


@pytest.mark.parametrize("special", ["/dev/zero", "fifo"])
def test_a_pose_that_is_no_regular_file_is_refused_at_once(special, fifo):
    from likeme.io.bag_import import _pose

    path = fifo if special == "fifo" else special
    with pytest.raises(CameraError, match=rf"{path}: is not a regular file"):
        _pose(None, path, None, "camera")  # type: ignore[arg-type]


def test_a_pose_with_a_huge_integer_is_one_line(tmp_path):
    from likeme.io.bag_import import _pose

    path = tmp_path / "pose.json"
    path.write_text("[[" + "1" * 5000 + "]]")
    with pytest.raises(CameraError, match=r"pose\.json: --pose: not valid JSON"):
        _pose(None, path, None, "camera")  # type: ignore[arg-type]


@pytest.mark.parametrize("bad", [float("nan"), float("inf")])
def test_a_nan_in_camera_to_table_is_named_not_called_a_shape_problem(bad):
    pose = np.eye(4).tolist()
    pose[1][3] = bad
    data = {"width": 4, "height": 4, "fx": 1, "fy": 1, "cx": 2, "cy": 2,
            "table_radius": 0.6, "max_objects": 1, "camera_to_table": pose}
    with pytest.raises(CameraError, match=rf"got {bad} at row 1, column 3") as info:
        Camera.from_json(json.loads(json.dumps(data)), where="camera.json")
    assert "shape" not in str(info.value)
