"""Goal inference for places, against a brute-force integration over the whole ranges."""

from __future__ import annotations

import re

import numpy as np
import pytest

from likeme.base.errors import DataError, UnknownNameError
from likeme.continuous import infer_place
from likeme.continuous.disc import disc_probability
from likeme.continuous.goals import STATED_TV

GRID = 200          # tensor-grid points per parameter axis of the reference [count]
CHUNK = 20000       # parameters predicted at once [count]


def _reference(model, kind, start, end, goals, tolerance):
    """L(g) = sum_a sum_theta hit_g lik / sum_a sum_theta hit_g over a tensor grid of every
    action's whole range (hit terms of a mode whose mean is farther than 8 sd from every
    goal, which add less than 1e-14, skipped)."""
    num, den = np.zeros(len(goals)), np.zeros(len(goals))
    lo_g, hi_g = goals.min(0) - tolerance, goals.max(0) + tolerance
    for m in model.for_kind(kind):
        axes = [np.linspace(lo, hi, GRID) for lo, hi in zip(m.low_, m.high_, strict=True)]
        theta = np.stack([a.ravel() for a in np.meshgrid(*axes, indexing="ij")], axis=1)
        for c in range(0, len(theta), CHUNK):
            pred = m.predict(start, theta[c:c + CHUNK])
            lik = m.density(pred, end)
            for k, mode in enumerate(m.modes_.modes_):
                if mode not in m.gps_:
                    continue
                mu, s = pred.mean[:, k], np.sqrt(pred.var[:, k])
                near = np.all((mu > lo_g - 8 * s) & (mu < hi_g + 8 * s), axis=1)
                if not near.any():
                    continue
                hit = pred.p_modes[near, k] * disc_probability(
                    mean=mu[near], var=pred.var[near, k], goal=goals[:, None, :],
                    radius=tolerance)
                num += hit @ lik[near]
                den += hit.sum(1)
    return num / den


@pytest.mark.slow
@pytest.mark.parametrize(("kind", "start", "end"), [
    ("pear", (0.1, 0.2), (0.15, -0.25)),
    ("chicken", (-0.1, -0.3), (0.05, 0.1)),
    ("lemon", (0.2, 0.3), (0.32, 0.12)),
])
def test_matches_brute_force_within_the_stated_error(small_model, kind, start, end):
    start, end = np.array(start), np.array(end)
    post = infer_place(small_model, kind=kind, start=start, end=end)
    side = int(round(np.sqrt(len(post.points))))
    pts = post.points.reshape(side, side, 2) if side * side == len(post.points) else None
    idx = np.linspace(0, len(post.points) - 1, 25).astype(int) if pts is None else None
    if pts is not None:
        sub = np.linspace(0, side - 1, 5).astype(int)
        flat = (sub[:, None] * side + sub[None, :]).ravel()
    else:
        flat = idx
    goals = post.points[flat]
    ref = _reference(small_model, kind, start, end, goals, post.tolerance)
    mine = post.probs[flat]
    tv = 0.5 * np.abs(mine / mine.sum() - ref / ref.sum()).sum()
    assert tv < STATED_TV, tv


def test_the_posterior_sits_on_the_demonstrated_end(small_model) -> None:
    end = np.array([0.12, -0.2])
    post = infer_place(small_model, kind="pear", start=np.array([0.0, 0.25]), end=end)
    assert np.hypot(*(post.mean_ - end)) < 0.01
    assert abs(post.probs.sum() - 1) < 1e-9
    sd = np.sqrt(np.linalg.eigvalsh(post.cov_))
    assert np.all(sd > 0.005) and np.all(sd < 0.04)    # about the tolerance's size
    assert np.hypot(*(post.map_ - end)) <= post.tolerance + 0.01


def test_an_unknown_kind_lists_the_known_ones(small_model) -> None:
    with pytest.raises(UnknownNameError, match="pear"):
        infer_place(small_model, kind="apple", start=np.zeros(2), end=np.zeros(2))


@pytest.mark.parametrize(("start", "end", "says"), [
    ((0.1, 0.2), (5.0, 5.0), "end (5, 5) is off the table"),
    ((0.1, 0.2), (0.61, 0.0), "end (0.61, 0) is off the table"),
    ((np.nan, 0.2), (0.1, 0.1), "start (nan, 0.2): give a finite position"),
    ((0.1,), (0.1, 0.1), "start (0.1,): give a finite position"),
])
def test_an_end_off_the_table_or_a_bad_point_is_one_error(small_model, start, end,
                                                         says) -> None:
    with pytest.raises(DataError, match=re.escape(says)):
        infer_place(small_model, kind="pear", start=start, end=end)
