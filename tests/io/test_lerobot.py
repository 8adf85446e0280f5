"""LeRobot v3.0 datasets out: info.json valid against the format's schema, the parquet
tables and the video as LeRobot reads them (offsets, tasks, frames), for exploration logs
and recorded demonstrations; bad input is one line, exit 2, nothing written."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import av
import cv2
import jsonschema
import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from likeme.core import DataError
from likeme.io.lerobot import COLOR_KEY, DEPTH_KEY, export_lerobot
from likeme.perception import load_recording, look_at, save_recording
from likeme.perception.synthetic import Ellipsoid, demonstration, render

SCHEMA = json.loads((Path(__file__).parent / "lerobot_v3_info.schema.json").read_text())
PEAR = Ellipsoid((0.05, 0.28, 0.03), (0.05, 0.03, 0.03), (120, 180, 60), yaw=0.5)
TRIALS = [("pear", "left", "push_right", "right"), ("lemon", "right", "place_left", "left"),
          ("pear", "left", "push_off_table", "off_table"), ("chicken", "right", "push_left",
                                                             "right")]


@pytest.fixture(scope="module")
def sources(tmp_path_factory):
    root = tmp_path_factory.mktemp("lerobot")
    cam = look_at((-0.5, 0.0, 1.5), (0.0, 0.0, 0.0), up=(1, 0, 0), width=320, height=240,
                  fx=262.5, fy=262.5)
    bg = render(cam, rng=np.random.default_rng(1))
    for name, target, motion, seed in (("push", (0.05, -0.28), "push", 3),
                                       ("place", (0.05, 0.9), "place", 4)):
        frames = demonstration(cam, (PEAR,), mover=0, target=target, lifted=motion == "place",
                               rng=np.random.default_rng(seed))
        save_recording(root / name, cam, bg, frames)
    log = root / "explore.jsonl"
    log.write_text("".join(json.dumps({"kind": k, "state": s, "action": a, "next_state": n,
                                       "seed": 1}) + "\n" for k, s, a, n in TRIALS))
    return root


def _tables(ds: Path):
    info = json.loads((ds / "meta/info.json").read_text())
    data = pq.read_table(ds / "data/chunk-000/file-000.parquet")
    episodes = pq.read_table(ds / "meta/episodes/chunk-000/file-000.parquet").to_pylist()
    tasks = pd.read_parquet(ds / "meta/tasks.parquet")  # as LeRobot's load_tasks does
    return info, data, episodes, tasks


def _check_layout(info, data, episodes, tasks):
    jsonschema.validate(info, SCHEMA)
    feats = info["features"]
    assert set(data.column_names) == {k for k, f in feats.items() if f["dtype"] != "video"}
    assert info["total_frames"] == data.num_rows == sum(e["length"] for e in episodes)
    assert info["total_episodes"] == len(episodes) and info["total_tasks"] == len(tasks)
    assert tasks.index.name == "task" and list(tasks.columns) == ["task_index"]
    idx = data.column("episode_index").to_numpy()
    for e in episodes:
        lo, hi = e["dataset_from_index"], e["dataset_to_index"]
        assert (idx[lo:hi] == e["episode_index"]).all() and hi - lo == e["length"]
        frame = data.column("frame_index").to_numpy()[lo:hi]
        assert frame.tolist() == list(range(e["length"]))
        ts = data.column("timestamp").to_numpy()[lo:hi]
        np.testing.assert_allclose(ts, frame / info["fps"], atol=1e-6)
        assert int(tasks.loc[e["tasks"][0]].task_index) == \
            data.column("task_index").to_numpy()[lo]
    assert data.column("index").to_numpy().tolist() == list(range(data.num_rows))


def test_log_trials_are_two_frame_episodes_with_the_goal_as_task(sources, tmp_path):
    res = export_lerobot([sources / "explore.jsonl"], tmp_path / "ds")
    info, data, episodes, tasks = _tables(tmp_path / "ds")
    _check_layout(info, data, episodes, tasks)
    assert (res.episodes, res.frames) == (4, 8) and info["video_path"] is None
    assert [e["tasks"] for e in episodes] == [[n] for *_, n in TRIALS]  # goal = state name here
    state = np.stack(data.column("observation.state").to_numpy(zero_copy_only=False))
    action = np.stack(data.column("action").to_numpy(zero_copy_only=False))
    names = info["features"]["observation.state"]["names"]
    assert names[:3] == ["kind.pear", "kind.lemon", "kind.chicken"]
    pear_left_after = state[1]  # trial 0, last frame: pear in right
    assert [names[j] for j in np.flatnonzero(pear_left_after)] == ["kind.pear", "state.right"]
    assert info["features"]["action"]["names"][int(action[0].argmax())] == "push_right"
    assert not action[1].any() and data.column("next.done").to_pylist()[:2] == [False, True]
    stats = json.loads((tmp_path / "ds/meta/stats.json").read_text())
    assert stats["action"]["count"] == [8] and len(stats["observation.state"]["mean"]) == 6


@pytest.mark.slow
def test_recordings_become_video_and_exact_depth(sources, tmp_path):
    proc = subprocess.run([sys.executable, "-m", "likeme.cli", "export-lerobot",
                           sources / "push", sources / "place", "-o", tmp_path / "ds"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "LeRobot v3.0, 2 episodes" in proc.stdout
    ds = tmp_path / "ds"
    info, data, episodes, tasks = _tables(ds)
    _check_layout(info, data, episodes, tasks)
    assert [e["tasks"] for e in episodes] == [["right"], ["off_table"]]  # what perception saw
    recs = [load_recording(sources / n) for n in ("push", "place")]
    assert info["fps"] == 15 and info["features"][COLOR_KEY]["info"]["video.fps"] == 15
    depth = data.column(DEPTH_KEY).to_pylist()
    assert np.array_equal(np.array(depth[3], np.uint16), recs[0][3].depth)
    assert np.array_equal(np.array(depth[episodes[1]["dataset_from_index"] + 2], np.uint16),
                          recs[1][2].depth)
    video = ds / info["video_path"].format(video_key=COLOR_KEY, chunk_index=0, file_index=0)
    with av.open(str(video)) as box:
        frames = [(float(f.pts * f.time_base), f.to_ndarray(format="rgb24"))
                  for f in box.decode(video=0)]
    assert len(frames) == info["total_frames"]
    ep = episodes[1]
    t = ep[f"videos/{COLOR_KEY}/from_timestamp"] + 5 / info["fps"]  # frame 5 of episode 1
    got = next(img for ts, img in frames if abs(ts - t) < 1e-4)
    err = np.abs(got.astype(float) - recs[1][5].color.astype(float)).mean()
    assert err < 3.0, err  # visually lossless H.264 (mean error in 8-bit levels)


def test_images_mode_stores_exact_pngs(sources, tmp_path):
    export_lerobot([sources / "push"], tmp_path / "ds", video=False)
    info, data, episodes, tasks = _tables(tmp_path / "ds")
    _check_layout(info, data, episodes, tasks)
    assert info["features"][COLOR_KEY]["dtype"] == "image" and info["video_path"] is None
    cell = data.column(COLOR_KEY).to_pylist()[4]
    img = cv2.cvtColor(cv2.imdecode(np.frombuffer(cell["bytes"], np.uint8), cv2.IMREAD_COLOR),
                       cv2.COLOR_BGR2RGB)
    assert np.array_equal(img, load_recording(sources / "push")[4].color)


@pytest.mark.slow
def test_bad_input_is_one_line_and_writes_nothing(sources, tmp_path):
    def run(*args):
        return subprocess.run([sys.executable, "-m", "likeme.cli", "export-lerobot",
                               *map(str, args)], capture_output=True, text=True, timeout=300)

    proc = run(sources / "explore.jsonl", sources / "push", "-o", tmp_path / "ds")
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "not both" in proc.stderr
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"kind": "pear", "state": "left", "action": "fly", "next_state": "left"}\n')
    proc = run(bad, "-o", tmp_path / "ds")
    assert proc.returncode == 2 and "unknown action 'fly'" in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.jsonl"]
    with pytest.raises(DataError, match="not a .jsonl exploration log"):
        export_lerobot([tmp_path / "nothing.txt"], tmp_path / "ds")
    code = ("import sys; sys.modules['pyarrow'] = None; from likeme.cli import main; "
            "sys.exit(main(sys.argv[1:]))")
    proc = subprocess.run([sys.executable, "-c", code, "export-lerobot", sources / "push", "-o",
                           tmp_path / "ds"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "install the 'lerobot' extra: pip install 'likeme[lerobot]'" in proc.stderr
