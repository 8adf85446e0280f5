"""The tracker's fast paths give what the direct ones give: the assignment taken without
a search when every row's cheapest column is clear is the exhaustive search's, and the
hand-reach test of all objects at once is the per-object one, bit for bit."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from likeme.perception.assign import CLEAR, _search, best_assignment
from likeme.perception.state import Detection
from likeme.perception.track_match import touches, touches_each

_COST = st.one_of(st.floats(0.0, 0.5), st.just(math.inf), st.just(0.1), st.just(0.1 + CLEAR),
                  st.just(0.1 + 2 * CLEAR))


@pytest.mark.slow
@settings(max_examples=400, deadline=None)
@given(st.integers(0, 4), st.integers(0, 4), st.data())
def test_the_clear_assignment_is_the_searchs(n_rows, n_cols, data):
    rows = data.draw(st.permutations(range(n_rows)))
    cols = sorted(data.draw(st.sets(st.integers(0, 6), min_size=n_cols, max_size=n_cols)))
    table = {(r, k): data.draw(_COST) for r in rows for k in cols}
    gates = [data.draw(st.sampled_from([0.05, 0.2, math.inf])) for _ in range(n_rows)]
    got = best_assignment(list(rows), cols, lambda r, k: table[r, k], gates)
    assert got == _search(list(rows), cols, table, gates)


def test_the_clear_path_is_taken_and_near_ties_are_searched():
    rows, cols = [0, 1], [0, 1]
    clear = {(0, 0): 0.01, (0, 1): 0.3, (1, 0): 0.3, (1, 1): 0.02}
    assert best_assignment(rows, cols, lambda r, k: clear[r, k], [1.0, 1.0]) == [(0, 0), (1, 1)]
    tie = {(0, 0): 0.1, (0, 1): 0.1 + CLEAR / 2, (1, 0): 0.1, (1, 1): 0.1}
    assert best_assignment(rows, cols, lambda r, k: tie[r, k], [1.0, 1.0]) == \
        _search(rows, cols, tie, [1.0, 1.0])


def _det(x: float, y: float, size: float) -> Detection:
    return Detection(centroid=(x, y), angle=0.0, size=(size, size / 2), height=0.03,
                     area_px=100, pixel_centroid=(0.0, 0.0), state="left")


def test_reach_of_all_objects_at_once_is_each_ones():
    rng = np.random.default_rng(0)
    for trial in range(300):
        hand = rng.normal(0, 0.3, (int(rng.integers(0, 300)), 3))
        hand = hand.astype(np.float32 if trial % 3 else np.float64)
        dets = [_det(float(rng.normal(0, 0.3)), float(rng.normal(0, 0.3)),
                     float(rng.uniform(0.01, 0.2))) for _ in range(int(rng.integers(0, 5)))]
        if len(hand) and dets:   # one exactly at the rim of its reach
            h = hand[int(rng.integers(len(hand)))]
            size = dets[0].size[0]
            dets[0] = _det(float(h[0]) + size / 2 + 0.1, float(h[1]), size)
        assert touches_each(hand, dets) == [touches(hand, d) for d in dets]


def test_priors_made_without_init_are_the_dataclasss():
    from dataclasses import fields

    from likeme.perception.merge import Prior
    from likeme.perception.track import _prior

    args = dict(xy=(0.1, -0.2), chroma=(0.3, 0.35), area_px=420, seen=False, top=0.04)
    fast, made = _prior(**args), Prior(**args)
    assert fast == made and hash(fast) == hash(made) and repr(fast) == repr(made)
    assert list(vars(fast)) == [f.name for f in fields(Prior)] and vars(fast) == vars(made)
