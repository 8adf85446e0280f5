"""Seeds of the benchmark's ray-cast corpus (``likeme.perception.corpus``) that round 2 read
wrong, one per failure mode, and the rules that fixed them on small made-up inputs."""

from __future__ import annotations

import numpy as np
import pytest

from likeme.perception import Background, Tracker, watch
from likeme.perception.corpus import score, synthetic_case
from likeme.perception.hand import Keep, hand_tip, kept
from likeme.perception.state import Detection

FAILED_IN_ROUND_2 = {
    # a skin-coloured object pushed off the table by the flat hand: lost inside the hand
    # (its keep disc stayed behind), then read as a hidden carry
    55: "skin-coloured push off the table",
    # ... pushed past a lemon that a sleeve hides: the lemon took the object's detection
    39: "skin-coloured push past an object under a sleeve",
    # a touching pair seen as one blob in a frame with a hand fragment elsewhere: not split
    37: "touching pair merged while a hand fragment is seen",
    # a skin-coloured object pushed over the edge, never seen again: the arm over its start
    # looked like a lifted hand
    71: "skin-coloured push over the edge, hand at table level",
}


#: (43, a pear's partial last glimpse under the arm, is pinned by the tracker test below)
FAILED_IN_ROUND_3 = {
    8: "a lemon pinched and carried over a pear touching another: split down the middle",
    90: "a chicken carried over another chicken: the merged blob ahead went to the still one",
    106: "a touching pair comes out from under the arm as one blob",
    160: "a lemon beside a pear under the arm: the merged blob went to the hidden lemon",
    235: "a touching pair seen as one in the first frame, apart in the second",
}
PINNED = {**FAILED_IN_ROUND_2, **FAILED_IN_ROUND_3}


@pytest.mark.slow
@pytest.mark.parametrize("seed", sorted(PINNED), ids=PINNED.get)
def test_corpus_seed_is_read_right(seed):
    camera, background, frames, truth, _ = synthetic_case(seed)
    w = watch(frames, camera=camera, background=Background.from_frames([background]))
    assert score(w, truth) == (True, True)


def test_the_tip_is_the_hand_point_farthest_from_where_the_arm_comes_in():
    arm = np.column_stack([np.linspace(0.7, 0.1, 60), np.linspace(0.0, 0.05, 60),
                           np.full(60, 0.1)])
    entry = arm[:5]
    assert hand_tip(arm, entry) == pytest.approx((0.1, 0.05))
    assert hand_tip(arm[::-1], arm[-5:]) == pytest.approx((0.7, 0.0))  # whichever end enters
    assert hand_tip(arm, arm[:0]) is None


def test_a_keep_disc_follows_the_hand_tip():
    pts = np.array([[0.30, 0.0, 0.02], [0.10, 0.0, 0.02], [0.30, 0.0, 0.2]])
    fixed = Keep((0.1, 0.0), 0.03, 0.05)
    follows = Keep((0.1, 0.0), 0.03, 0.05, follow=(0.15, 0.0))
    assert kept(pts, [fixed], (0.35, 0.0)).tolist() == [False, True, False]
    # the tip moved 20 cm: so did what it pushes (not above its top, though)
    assert kept(pts, [follows], (0.35, 0.0)).tolist() == [True, False, False]


def _det(x, y, h=0.06):
    return Detection(centroid=(x, y), angle=0.0, size=(0.08, 0.06), height=h, area_px=400,
                     pixel_centroid=(0.0, 0.0), state="left")


@pytest.mark.parametrize("hand_near, takes", [(False, False), (True, True)])
def test_only_an_object_the_hand_reached_takes_a_far_detection(hand_near, takes):
    """An object hidden in place (its place still covered, the hand never near it) does not
    take a detection elsewhere; one the hand reached does."""
    t = Tracker(max_objects=2)
    t.update(0, [_det(0.0, 0.2), _det(0.0, -0.2)], hand=np.zeros((0, 3)))
    hand = np.array([[0.05 if hand_near else 0.4, 0.2, 0.1]])
    t.update(1, [_det(0.0, -0.2)], occupied=lambda xy: True, hand=hand)   # 0 hidden
    t.update(2, [_det(0.0, -0.2), _det(0.3, -0.3)], occupied=lambda xy: True,
             hand=np.zeros((0, 3)))
    hidden = t.objects[0]
    assert (2 in hidden.seen) == takes
