"""Simulator frames after exploration trials (issue: lemons seen ``off_table``): the lemon,
the smallest calibrated object, is found by detect() in the frame the robot sees once its arm
is home, with a wide margin over the smallest-blob rule, and depth speckle stays far below it.

The seeds are exploration trials whose lemon vanished with the authors' 0.3 % rule (the
lemon's blob was 94-108 grid px against a 106 px minimum)."""

from __future__ import annotations

import math

import pytest

from likeme.perception import Background, detect
from likeme.perception.segment import MIN_AREA_FRAC, segment, table_geometry
from likeme.perception.skin import SkinModel

TRIALS = [  # start state, action, seed (from `likeme explore --kinds lemon --trials 10`)
    ("left", "push_left", 2643739248497581188),
    ("left", "push_right", 2525538709259701993),
    ("right", "push_right", 2249170473566914235),
    ("left", "push_off_table", 6032036898724513423),
]



@pytest.mark.parametrize("state, action, seed", TRIALS)
def test_lemon_after_a_trial_is_seen_where_it_is(table, state, action, seed):
    table.reset({"object": ("lemon", state)}, seed=seed)
    background = Background.from_frames([table.observe_background()])
    table.act("object", action)
    truth = table.state("object")
    assert truth != "off_table"  # these lemons stayed on the table
    frame = table.observe()
    camera = table.camera
    dets = detect(frame, camera=camera, background=background)
    assert len(dets) == 1
    lemon = dets[0]
    assert lemon.state == truth
    xy = table.data.body("object").xipos[:2]
    assert math.dist(lemon.centroid, xy) < 0.015
    min_px = MIN_AREA_FRAC * table_geometry(camera).table_area_px
    assert lemon.area_px > 2 * min_px  # not at the edge of the rule
    seg = segment(frame, camera=camera, background=background, skin=SkinModel.default(),
                  min_area_frac=1e-6)  # every blob of at least one pixel
    speckle = [len(b.u) * 4 for b in seg.blobs
               if math.dist(b.points[:, :2].mean(axis=0), xy) > 0.05]
    assert max(speckle, default=0) < min_px / 2  # and far above the noise
