"""Identity through crossings and occlusions, and touching objects: each rule that fixed the
ray-cast corpus seeds round 3 read wrong (those seeds are pinned in test_corpus), on small inputs
(``likeme.perception.track``: appearance at rest, re-identification by colour;
``likeme.perception.merge``: colour and hidden objects in a split; the tracker's restart
on the scene before the hand)."""

from __future__ import annotations

import numpy as np
import pytest

from likeme.perception import Tracker
from likeme.perception.corpus import kind_looks
from likeme.perception.merge import Prior, pixel_chroma, split_merged
from likeme.perception.segment import Blob
from likeme.perception.state import Detection


def _chroma(kind: str) -> tuple[float, float]:
    """The chromaticity of the corpus's ``kind`` (its colour in the domain file)."""
    r, g = pixel_chroma(np.array([kind_looks()[kind][1]], dtype=np.uint8))[0]
    return float(r), float(g)


LEMON, PEAR = _chroma("lemon"), _chroma("pear")

def _det(x, y, h=0.06, chroma=LEMON, area=400):
    return Detection(centroid=(x, y), angle=0.0, size=(0.08, 0.06), height=h, area_px=area,
                     pixel_centroid=(0.0, 0.0), state="left", chroma=chroma)


NO_HAND, HAND_FAR = np.zeros((0, 3)), np.array([[0.5, 0.5, 0.1]])


def test_a_hidden_object_comes_back_where_it_stood_not_only_where_it_vanished():
    t = Tracker(max_objects=2)
    t.update(0, [_det(0.0, 0.2), _det(0.0, -0.2, chroma=PEAR)], hand=NO_HAND)
    t.update(1, [_det(0.0, 0.2), _det(0.03, -0.19, chroma=PEAR)], hand=HAND_FAR)  # a glimpse
    t.update(2, [_det(0.0, 0.2)], occupied=lambda xy: True, hand=HAND_FAR)
    t.update(3, [_det(0.0, 0.2), _det(-0.005, -0.2, chroma=PEAR)], occupied=lambda xy: True,
             hand=HAND_FAR)     # 3.5 cm from the glimpse, 0.5 cm from where it stood
    assert 3 in t.objects[1].seen


@pytest.mark.parametrize("chroma, takes", [(PEAR, True), (LEMON, False)])
def test_an_object_re_identified_elsewhere_has_its_colour(chroma, takes):
    t = Tracker(max_objects=2)
    t.update(0, [_det(0.0, 0.2, chroma=PEAR), _det(0.0, -0.2)], hand=NO_HAND)
    t.update(1, [_det(0.0, -0.2)], occupied=lambda xy: False, hand=HAND_FAR)   # 0 vacated
    t.update(2, [_det(0.0, -0.2), _det(0.3, 0.3, chroma=chroma)], occupied=lambda xy: False,
             hand=HAND_FAR)
    assert (2 in t.objects[0].seen) == takes


def test_the_scene_before_the_hand_restarts_with_more_objects():
    t = Tracker(max_objects=3)
    t.update(0, [_det(0.0, 0.0, area=800)], hand=NO_HAND)
    t.restart(1, [_det(-0.04, 0.0), _det(0.04, 0.0)])
    t.update(2, [_det(-0.04, 0.0), _det(0.04, 0.0)], hand=NO_HAND)
    assert [sorted(o.seen) for o in t.objects] == [[1, 2], [1, 2]] and t.frames == [0, 1, 2]


def _two_halves(length=0.04):
    """A blob of a 4 cm lemon at x < 0 touching a pear of ``length`` [m] at x >= 0, on a
    2 mm grid; returns the blob and its colours."""
    xs, ys = np.meshgrid(np.arange(-0.04, length, 0.002), np.arange(-0.02, 0.02, 0.002))
    pts = np.column_stack([xs.ravel(), ys.ravel(), np.full(xs.size, 0.05)])
    colors = np.where((xs.ravel() < 0)[:, None], [[235, 220, 40]], [[150, 190, 60]])
    n = len(pts)
    return Blob(u=np.arange(n), v=np.zeros(n, int), points=pts), colors.astype(np.uint8)


def test_a_split_follows_the_colour_edge_not_the_middle_between_the_priors():
    blob, colors = _two_halves(0.08)   # k-means in x-y alone cuts it at x = 0.02
    priors = [Prior((-0.02, 0.0), LEMON, 400), Prior((0.04, 0.0), PEAR, 800)]
    parts = split_merged([blob], priors, colors=lambda b: colors[b.u], step=1)
    assert len(parts) == 2
    for p in parts:
        assert len(np.unique(colors[p.u], axis=0)) == 1    # each part one colour
    plain = split_merged([blob], [p.xy for p in priors])   # without colours: the middle
    assert any(len(np.unique(colors[p.u], axis=0)) == 2 for p in plain)


@pytest.mark.parametrize("area, parts", [(400, 2), (1000, 1)])
def test_a_hidden_object_is_split_out_only_of_a_blob_with_room_for_it(area, parts):
    blob, colors = _two_halves()   # 800 points
    priors = [Prior((-0.02, 0.0), LEMON, area, seen=False), Prior((0.02, 0.0), PEAR, 400)]
    out = split_merged([blob], priors, colors=lambda b: colors[b.u], step=1)
    assert len(out) == parts


def test_a_find_elsewhere_not_seen_again_is_undone():
    t = Tracker(max_objects=2)
    t.update(0, [_det(0.0, 0.2), _det(0.0, -0.2, chroma=PEAR)], hand=NO_HAND)
    t.update(1, [_det(0.0, -0.2, chroma=PEAR)], occupied=lambda xy: False, hand=HAND_FAR)
    t.update(2, [_det(0.0, -0.2, chroma=PEAR), _det(0.3, 0.3)], occupied=lambda xy: False,
             hand=HAND_FAR)                    # a one-frame look-alike (a hand fragment)
    t.update(3, [_det(0.0, -0.2, chroma=PEAR)], occupied=lambda xy: False, hand=HAND_FAR)
    lost = t.objects[0]
    assert sorted(lost.seen) == [0] and lost.last.centroid == (0.0, 0.2)


@pytest.mark.parametrize("steps, takes_ahead", [((0.06, 0.06), True), ((-0.02, 0.06), False)])
def test_a_steady_mover_is_looked_for_ahead(steps, takes_ahead):
    """Two detections, one beside the last place and one a steady step ahead: the carried
    object takes the one ahead only if its last two steps agree."""
    t = Tracker(max_objects=2)
    a, b = steps
    t.update(0, [_det(0.0, 0.0, h=0.16), _det(0.3, 0.3)], hand=NO_HAND)
    t.update(1, [_det(a, 0.0, h=0.16), _det(0.3, 0.3)], hand=NO_HAND)
    t.update(2, [_det(a + b, 0.0, h=0.16), _det(0.3, 0.3)], hand=NO_HAND)
    x = a + b
    t.update(3, [_det(x + 0.065, 0.0, h=0.16), _det(x - 0.06, 0.0, h=0.16)], hand=NO_HAND)
    assert (t.objects[0].last.centroid[0] > x) == takes_ahead


def test_no_point_far_above_an_objects_last_top_goes_to_it():
    """A lemon carried over another lemon (same colour): the points above the low one's
    top go to the carried one, wherever they are."""
    xs, ys = np.meshgrid(np.arange(-0.04, 0.04, 0.002), np.arange(-0.02, 0.02, 0.002))
    high = xs.ravel() > -0.025                            # the carried one, off-centre
    pts = np.column_stack([xs.ravel(), ys.ravel(), np.where(high, 0.15, 0.05)])
    blob = Blob(u=np.arange(len(pts)), v=np.zeros(len(pts), int), points=pts)
    priors = [Prior((-0.02, 0.0), top=0.06), Prior((0.02, 0.0), top=0.16)]
    low, up = sorted(split_merged([blob], priors, step=1), key=lambda b: b.points[:, 2].max())
    assert low.points[:, 2].max() == pytest.approx(0.05) and np.all(up.points[:, 2] > 0.1)


@pytest.mark.parametrize("step, over", [(0.05, True), (0.02, False)])
def test_a_slide_last_seen_heading_over_the_edge_went_over(step, over):
    """Last seen 13 cm inside a 60 cm table's edge, sliding steadily outwards: three more
    steps of 5 cm take it over (a push off the table), of 2 cm do not."""
    from likeme.perception.reading import _heading_over
    from likeme.spec import load_domain

    seen = {i: _det(0.0, 0.47 - (2 - i) * step) for i in range(3)}
    assert _heading_over(seen, [0, 1, 2], [0, 1, 2, 3], load_domain(None), 0.06, 0.03) == over
    lifted = {i: _det(0.0, 0.47 - (2 - i) * step, h=0.2) for i in range(3)}   # a carry
    assert not _heading_over(lifted, [0, 1, 2], [0, 1, 2, 3], load_domain(None), 0.06, 0.03)
