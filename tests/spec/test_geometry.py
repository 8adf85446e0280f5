"""Region geometry: every point of the table plane has exactly one state, samples land
in their own region, and the shapes measure what they say -- on the shipped domains and
on random ones (hypothesis)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from likeme.spec import Polygon, Rectangle, load_domain, parse_domain
from likeme.spec.check import OVERLAP_TOLERANCE

FOUR = Path(__file__).resolve().parents[2] / "examples" / "domains" / "four-regions.toml"
SHIPPED = {"paper": load_domain(None), "four": load_domain(FOUR)}
coord = st.floats(-1.5, 1.5, allow_nan=False)


def _cut_domain(cuts: list[float], angle: float, table: dict) -> dict:
    """States s0..sk: half-plane, bands, half-plane across the table along ``angle``,
    then outside; one push toward each."""
    n = [float(np.cos(angle)), float(np.sin(angle))]
    cuts = sorted(cuts)
    regions: dict = {}
    regions["s0"] = {"shape": "half_plane", "normal": [-n[0], -n[1]], "offset": -cuts[0]}
    for i, (lo, hi) in enumerate(zip(cuts, cuts[1:], strict=False), start=1):
        regions[f"s{i}"] = {"shape": "band", "normal": n, "range": [lo, hi]}
    regions[f"s{len(cuts)}"] = {"shape": "half_plane", "normal": n, "offset": cuts[-1]}
    regions["out"] = {"shape": "outside", "centre": [0.0, 2.0]}
    for r in regions.values():
        if r["shape"] != "outside":
            r["spawn"] = {"x": [-0.5, 0.5], "y": [-0.5, 0.5], "margin": 0.0}
    return {"states": list(regions), "kinds": ["pear"], "table": table, "regions": regions,
            "actions": {f"push_{s}": {"skill": "push", "target": s} for s in regions}}


tables = st.one_of(
    st.builds(lambda r: {"shape": "disc", "radius": r}, st.floats(0.4, 0.8)),
    st.builds(lambda w, h: {"shape": "rectangle", "x": [-w, w], "y": [-h, h]},
              st.floats(0.4, 0.8), st.floats(0.4, 0.8)),
    st.builds(lambda r: {"shape": "polygon", "points": [[r, 0], [0, r], [-r, 0], [0, -r]]},
              st.floats(0.5, 0.8)))
random_domains = st.builds(
    _cut_domain, st.lists(st.floats(-0.3, 0.3), min_size=1, max_size=3, unique=True)
    .filter(lambda c: min(np.diff(sorted(c)), default=1.0) > 0.05),
    st.floats(0.0, 2 * np.pi), tables).map(lambda d: parse_domain(d, where="random"))


def _exactly_one(spec, xy) -> None:
    depth = np.array([r.depth(xy) for r in spec.regions.values()])
    assert (depth >= 0).sum() >= 1                   # some region holds it
    assert (depth > OVERLAP_TOLERANCE).sum() <= 1    # at most one holds it inside
    state = spec.state_of(xy)
    assert spec.regions[state].contains(xy)
    assert spec.domain.states[int(spec.state_index(np.array([xy]))[0])] == state


@pytest.mark.parametrize("name", sorted(SHIPPED))
@given(x=coord, y=coord)
@settings(max_examples=150, deadline=None)
def test_every_point_of_a_shipped_domain_has_exactly_one_state(name, x, y):
    _exactly_one(SHIPPED[name], (x, y))


@settings(max_examples=25, deadline=None)
@given(spec=random_domains, points=st.lists(st.tuples(coord, coord), min_size=5, max_size=5),
       seed=st.integers(0, 2**32 - 1))
def test_random_domains_partition_the_plane_and_sample_in_their_own_region(spec, points, seed):
    for xy in points:
        _exactly_one(spec, xy)
    rng = np.random.default_rng(seed)
    for state, region in spec.regions.items():
        assert spec.state_of(region.sample(rng)) == state


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_samples_land_in_their_own_region(name):
    spec = SHIPPED[name]
    rng = np.random.default_rng(7)
    for state, region in spec.regions.items():
        pts = np.array([region.sample(rng) for _ in range(200)])
        assert np.all(spec.state_index(pts) == spec.domain.states.index(state))
        assert region.contains(np.asarray(region.centre)) or not region.on_table


def test_the_paper_split_is_the_line_y_equals_zero():
    spec = SHIPPED["paper"]
    assert spec.state_of((0.3, 1e-6)) == "left"
    assert spec.state_of((0.3, -1e-6)) == "right"
    assert spec.state_of((0.0, 0.6)) == "left"          # the edge is on the table
    assert spec.state_of((0.0, 0.6001)) == "off_table"


def test_a_corner_of_a_rectangular_table_is_on_the_table():
    spec = parse_domain(_cut_domain([0.0], np.pi / 2, {"shape": "rectangle", "x": [-0.6, 0.6],
                                                       "y": [-0.4, 0.4]}), where="rect")
    assert spec.state_of((0.58, 0.38)) != spec.outside_state     # beyond a 0.6 m disc
    assert spec.state_of((0.61, 0.0)) == spec.outside_state


@given(x=coord, y=coord, w=st.floats(0.1, 1.0), h=st.floats(0.1, 1.0))
@settings(max_examples=100, deadline=None)
def test_a_polygon_rectangle_agrees_with_the_rectangle(x, y, w, h):
    rect = Rectangle((-w, w), (-h, h))
    poly = Polygon(tuple(map(tuple, rect.vertices())))
    inside_r, inside_p = rect.depth((x, y)) >= 0, poly.depth((x, y)) >= 0
    near_edge = abs(float(rect.depth((x, y)))) < 1e-9
    assert inside_r == inside_p or near_edge
    if inside_r:  # inside, both are the distance to the nearest side
        assert float(poly.depth((x, y))) == pytest.approx(float(rect.depth((x, y))), abs=1e-9)


def test_push_aims_straight_across_a_boundary():
    spec = SHIPPED["paper"]
    aim = spec.regions["right"].aim((0.2, 0.3), lateral_limit=0.35)
    np.testing.assert_allclose(aim, (0.2, -0.28))
    aim = spec.regions["left"].aim((0.5, -0.3), lateral_limit=0.35)
    np.testing.assert_allclose(aim, (0.35, 0.28))
    np.testing.assert_allclose(spec.regions["left"].outward((0.1, 0.2)), (0.0, 1.0))
