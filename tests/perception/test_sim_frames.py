"""Frames rendered by the simulator (likeme.world): the simulated human's demonstrations,
place and push, several kinds and directions, read back by watch() as the world's ground
truth says they happened -- one of them through a frame folder on disk."""

from __future__ import annotations

import math

import numpy as np
import pytest

from likeme.perception import Background, load_recording, save_recording, watch

SCENE = {"pear": ("pear", "left"), "lemon": ("lemon", "right"), "chicken": ("chicken", "right")}
CASES = [  # seed, object, motion, target (seeds whose scenes leave the path clear)
    (3, "lemon", "push", "left"),
    (4, "chicken", "push", "off_table"),
    (5, "pear", "place", "off_table"),
    (6, "chicken", "place", "left"),
]



@pytest.mark.slow
@pytest.mark.parametrize("seed, name, motion, target", CASES)
def test_simulated_demonstration_is_read_back(table, tmp_path, seed, name, motion, target):
    table.reset(SCENE, seed=seed)
    start = {n: table.state(n) for n in SCENE}
    xy = {n: table.data.body(n).xpos[:2].copy() for n in SCENE}
    background = table.observe_background()
    frames = table.demonstrate(name, motion=motion, target=target)
    end = {n: table.state(n) for n in SCENE}
    assert end[name] == target  # the simulated human always succeeds
    if seed == 3:  # through the folder format, as a real-camera user would
        rec = load_recording(save_recording(tmp_path / "demo", table.camera, background, frames))
        w = watch(rec)
    else:
        w = watch(frames, camera=table.camera, background=Background.from_frames([background]))
    assert w.frames_skipped == 0 and len(w.objects) == 3
    by_name = {}
    for obj in w.objects:
        nearest = min(SCENE, key=lambda n: math.dist(obj.centroid_start, xy[n]))
        assert math.dist(obj.centroid_start, xy[nearest]) < 0.02
        by_name[nearest] = obj
    assert sorted(by_name) == sorted(SCENE)
    for n, obj in by_name.items():
        assert (obj.initial, obj.final) == (start[n], end[n])
        assert obj.motion == (motion if n == name else "none")
    if target != "off_table":
        assert math.dist(by_name[name].centroid_end, table.data.body(name).xpos[:2]) < 0.02
    assert np.isfinite(by_name[name].max_lift)
