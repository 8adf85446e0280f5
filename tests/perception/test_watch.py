"""Scripted demonstrations (place and push, several objects and directions) read back:
initial and final states, motion type, the others unmoved, the hand never an object."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from perception_scenes import LEMON, OBJECTS, PEAR

from likeme.base.errors import FrameError
from likeme.perception import Frame, Tracker, watch
from likeme.perception.merge import split_merged
from likeme.perception.segment import Blob
from likeme.perception.state import Detection
from likeme.perception.synthetic import Ellipsoid, arm_towards, demonstration, render

CASES = [  # mover, target, motion, initial, final
    (0, (0.05, -0.28), "push", "left", "right"),
    (0, (0.05, -0.28), "place", "left", "right"),
    (1, (-0.15, 0.3), "place", "right", "left"),
    (1, (-0.1, -0.85), "push", "right", "off_table"),
    (0, (0.1, 0.9), "place", "left", "off_table"),
    (2, (0.25, 0.2), "push", "right", "left"),  # the skin-coloured chicken
]


@pytest.mark.parametrize("mover, target, motion, initial, final", CASES)
def test_demonstration_is_read_back(camera, background, mover, target, motion, initial,
                                    final):
    rng = np.random.default_rng(10 + mover)
    frames = demonstration(camera, OBJECTS, mover=mover, target=target,
                           lifted=motion == "place", rng=rng)
    w = watch(frames, camera=camera, background=background)
    assert w.frames_used == len(frames) and w.frames_skipped == 0
    assert len(w.objects) == 3  # the hand is never an object
    moved = w.moved
    assert len(moved) == 1
    obj = moved[0]
    assert (obj.initial, obj.final, obj.motion) == (initial, final, motion)
    assert math.dist(obj.centroid_start, OBJECTS[mover].centre[:2]) < 0.01
    if final != "off_table":
        assert obj.seen_at_end and math.dist(obj.centroid_end, target) < 0.01
    assert (obj.max_lift > 0.08) == (motion == "place")
    for other in w.objects:
        if other is not obj:
            assert other.motion == "none" and other.initial == other.final


def test_object_hidden_by_the_arm_keeps_its_identity(camera, background):
    rng = np.random.default_rng(20)
    arm = arm_towards((LEMON.centre[0], LEMON.centre[1] + 0.1, 0.12), from_angle=-math.pi / 2,
                      radius=0.07, length=1.6)  # lies right over the lemon
    moved = replace(PEAR, centre=(0.05, -0.05, PEAR.centre[2]))
    scenes = [[PEAR, LEMON]] * 3 + [[PEAR, LEMON, arm]] * 4 + [[moved, LEMON, arm]] \
        + [[moved, LEMON]] * 3
    frames = [render(camera, s, rng=rng, noise_mm=2.0, dropout=0.01) for s in scenes]
    w = watch(frames, camera=camera, background=background)
    assert len(w.objects) == 2
    lemon = min(w.objects, key=lambda o: math.dist(o.centroid_start, LEMON.centre[:2]))
    hidden = [i for i, c in lemon.track if c is None]
    assert hidden and set(hidden) <= set(range(3, 8))
    assert lemon.motion == "none" and lemon.seen_at_end
    pear = next(o for o in w.objects if o is not lemon)
    assert (pear.initial, pear.final, pear.motion) == ("left", "right", "push")


def test_unusable_frames_are_skipped_and_counted(camera, background):
    rng = np.random.default_rng(21)
    frames = demonstration(camera, OBJECTS, mover=0, target=(0.05, -0.28), lifted=False,
                           rng=rng)
    blank = Frame(frames[0].color, np.zeros_like(frames[0].depth))
    frames[4] = blank
    frames[9] = blank
    w = watch(frames, camera=camera, background=background)
    assert (w.frames_used, w.frames_skipped) == (len(frames) - 2, 2)
    assert [i for i, _ in w.skipped] == [4, 9]
    assert w.moved[0].final == "right"
    with pytest.raises(FrameError, match="no usable frame"):
        watch([blank, blank], camera=camera, background=background)


def _det(x, y, area=500):
    return Detection(centroid=(x, y), angle=0.0, size=(0.1, 0.05), height=0.06, area_px=area,
                     pixel_centroid=(0.0, 0.0), state="left" if y > 0 else "right")


def test_tracker_flicker_never_becomes_an_object():
    t = Tracker(max_objects=3, confirm_frames=3)
    t.update(0, [_det(0.0, 0.3)])
    t.update(1, [_det(0.0, 0.3), _det(0.3, -0.3)])   # a fragment for two frames
    t.update(2, [_det(0.0, 0.3), _det(0.3, -0.3)])
    t.update(3, [_det(0.0, 0.3)])
    assert [tr.id for tr in t.objects] == [0]
    for k in range(4, 7):                              # a real newcomer stays
        t.update(k, [_det(0.0, 0.3), _det(-0.3, -0.3)])
    assert len(t.objects) == 2


def test_tracker_reidentifies_a_far_jump_while_missing():
    t = Tracker(max_objects=3)
    t.update(0, [_det(0.0, 0.3), _det(0.2, -0.3)])
    t.update(1, [_det(0.2, -0.3)])                     # object 0 hidden
    t.update(2, [_det(0.0, -0.5), _det(0.2, -0.3)])    # reappears 0.8 m away
    assert len(t.objects) == 2
    assert t.objects[0].last.centroid == (0.0, -0.5)


def test_tracker_near_tie_keeps_identities():
    # both objects jump out of the gate (e.g. after a garbage frame); closest pair first would
    # give object 0 the nearer detection (0.294 m) and object 1 the far one; the least total
    # distance keeps each on its own
    t = Tracker(max_objects=3)
    t.update(0, [_det(0.0, 0.0), _det(0.0, 1.0)])
    t.update(1, [_det(0.3, 0.0), _det(-0.29, 0.05)])
    assert [tr.last.centroid for tr in t.objects] == [(0.3, 0.0), (-0.29, 0.05)]


def test_object_pushed_against_another_stays_two_objects(camera, background):
    a = Ellipsoid((0.1, 0.25, 0.04), (0.04, 0.04, 0.04), (230, 210, 40))
    b = Ellipsoid((0.1, -0.1, 0.035), (0.06, 0.035, 0.035), (120, 180, 60), yaw=0.3)
    rng = np.random.default_rng(22)
    scenes = [[a, b]] * 3
    for y in np.linspace(0.25, -0.023, 8):  # a ends touching b: one blob
        moved = replace(a, centre=(0.1, float(y), 0.04))
        hand = arm_towards((0.1, float(y) + 0.09, 0.04), from_angle=math.pi / 2, length=1.6)
        scenes.append([moved, b, hand])
    scenes += [[moved, b]] * 3
    frames = [render(camera, s, rng=rng, noise_mm=2.0, dropout=0.01) for s in scenes]
    w = watch(frames, camera=camera, background=background)
    assert len(w.objects) == 2
    pushed = next(o for o in w.objects if o.motion != "none")
    still = next(o for o in w.objects if o is not pushed)
    assert (pushed.initial, pushed.final, pushed.motion) == ("left", "right", "push")
    assert pushed.seen_at_end and math.dist(pushed.centroid_end, (0.1, -0.023)) < 0.015
    assert (still.initial, still.final) == ("right", "right")
    assert math.dist(still.centroid_end, (0.1, -0.1)) < 0.015


def _blob(xy):
    pts = np.column_stack([xy, np.full(len(xy), 0.05)]).astype(np.float32)
    idx = np.arange(len(xy))
    return Blob(u=idx, v=idx, points=pts)


def test_split_merged_only_when_an_object_vanished():
    rng = np.random.default_rng(23)
    a = rng.normal((0.0, 0.0), 0.015, (300, 2))
    b = rng.normal((0.07, 0.0), 0.015, (300, 2))
    merged = _blob(np.vstack([a, b]))
    parts = split_merged([merged], [(0.0, 0.0), (0.07, 0.0)])
    assert len(parts) == 2
    centres = sorted(float(p.points[:, 0].mean()) for p in parts)
    assert abs(centres[0]) < 0.01 and abs(centres[1] - 0.07) < 0.01
    # both objects still seen apart: nothing is split, even with a prior inside a blob
    assert len(split_merged([_blob(a), _blob(b)], [(0.0, 0.0), (0.01, 0.0)])) == 2
    # one prior only: nothing to split
    assert split_merged([merged], [(0.0, 0.0)]) == [merged]
