"""What one inference + choice computes once and shares gives the plain computation's
values bit for bit: shared predictions and cell masses, a GP's remembered kernel, the disc
integral's whole-circle nodes, the mode probabilities computed in place, and every cache,
whatever the order of the questions."""

from __future__ import annotations

import numpy as np
import pytest

from likeme.continuous import boxes as bx
from likeme.continuous import decide_place, goals, infer_place, learn_continuous
from likeme.continuous.disc import disc_probability
from likeme.continuous.logit import _EXP_MAX, features
from likeme.continuous.raster import bin_masses

CASES = 6   # seeded demonstrations [count]


def _demos(spec, seed: int) -> list[tuple[str, np.ndarray, np.ndarray, np.ndarray]]:
    rng = np.random.default_rng(seed)
    regions = [r for r in spec.regions.values() if r.reachable]   # ends on the table
    return [(spec.domain.kinds[int(rng.integers(len(spec.domain.kinds)))],
             np.asarray(regions[int(rng.integers(len(regions)))].sample(rng)),
             np.asarray(regions[int(rng.integers(len(regions)))].sample(rng)),
             np.asarray(regions[int(rng.integers(len(regions)))].sample(rng)))
            for _ in range(CASES)]


def _same(a, b) -> bool:
    return (np.array_equal(a.goal.probs, b.goal.probs)
            and np.array_equal(a.goal.points, b.goal.points)
            and a.choice == b.choice and a.reason == b.reason)


def test_shared_terms_give_the_plain_posterior(small_model, spec, monkeypatch) -> None:
    shared = [infer_place(small_model, kind=k, start=s, end=e)
              for k, s, e, _ in _demos(spec, 5)]

    def plain(self, m, box, modes, seed=goals.INTEGRAND_SEED):   # every term afresh
        u, vol = bx.sample(box, seed)
        return u, vol, m.predict(self.start, bx.theta(m, u)), {}

    monkeypatch.setattr(goals._Samples, "get", plain)
    for post, (k, s, e, _) in zip(shared, _demos(spec, 5), strict=True):
        ref = infer_place(small_model, kind=k, start=s, end=e)
        assert np.array_equal(post.probs, ref.probs)
        assert np.array_equal(post.points, ref.points)


def test_caches_do_not_change_decisions(small_log, small_model, spec) -> None:
    demos = _demos(spec, 6)
    seen = [decide_place(small_model, kind=k, start=s, end=e, robot_start=o)
            for k, s, e, o in demos] + [decide_place(small_model, kind=k, start=s, end=e)
                                        for k, s, e, _ in demos]
    fresh = learn_continuous(small_log, spec)     # empty caches, the questions reversed
    again = [decide_place(fresh, kind=k, start=s, end=e) for k, s, e, _ in demos[::-1]]
    again = [decide_place(fresh, kind=k, start=s, end=e, robot_start=o)
             for k, s, e, o in demos] + again[::-1]
    assert all(_same(a, b) for a, b in zip(seen, again, strict=True))


def test_a_prediction_filled_in_later_equals_one_made_at_once(small_model) -> None:
    m = next(a for a in small_model.actions_.values() if len(a.gps_) > 1)
    ks = [k for k, mode in enumerate(m.modes_.modes_) if mode in m.gps_]
    theta = bx.theta(m, bx.sobol_unit(256, len(m.names_), 9))
    start = np.array([0.1, -0.2])
    whole = m.predict(start, theta)
    part = m.predict(start, theta, ks[:1])
    assert np.isnan(part.mean[:, ks[1]]).all()
    m.predict(start, theta, ks[1:], into=part)
    for a, b in ((whole.p_modes, part.p_modes), (whole.mean, part.mean),
                 (whole.var, part.var)):
        assert np.array_equal(a, b, equal_nan=True)


@pytest.mark.parametrize("start", [(0.1, -0.2), (-0.3, 0.25)])
def test_a_remembered_kernel_gives_the_same_prediction(small_model, start) -> None:
    m = next(iter(small_model.actions_.values()))
    z = m.inputs(np.array(start), bx.theta(m, bx.sobol_unit(1024, len(m.names_), 0)))
    for gp in m.gps_.values():
        plain = gp.predict(z, shared=2)
        for _ in range(2):                     # the first call keeps it, the second uses it
            assert all(np.array_equal(a, b) for a, b in
                       zip(gp.predict(z, shared=2, remember=True), plain, strict=True))


def test_shared_cell_masses_are_the_terms_own(small_model) -> None:
    m = next(iter(small_model.actions_.values()))
    k = next(i for i, mode in enumerate(m.modes_.modes_) if mode in m.gps_)
    u = bx.sobol_unit(512, len(m.names_), 4)
    pred = m.predict(np.array([0.0, 0.1]), bx.theta(m, u))
    centre = np.median(pred.mean[:, k], axis=0)
    edges = [c - 0.1 + 0.2 / 64 * np.arange(65) for c in centre]
    wide = np.full(len(u), 1.0 / len(u))
    narrow = np.exp(-0.5 * ((pred.mean[:, k] - centre) ** 2).sum(1) / 0.02 ** 2)
    seen: dict = {}
    bin_masses(pred, edges, wide, k, seen)          # all the rows: the masses kept
    assert np.array_equal(bin_masses(pred, edges, narrow, k, seen),
                          bin_masses(pred, edges, narrow, k))
    assert np.array_equal(bin_masses(pred, edges, wide, k, seen),
                          bin_masses(pred, edges, wide, k))


def test_the_whole_circle_nodes_are_the_computed_ones() -> None:
    rng = np.random.default_rng(0)
    mean = rng.normal(0.0, 0.05, (400, 2))
    var = rng.uniform(0.002, 0.03, (400, 2)) ** 2       # some rows cut, most whole
    goal = np.array([0.01, -0.02])
    rows = disc_probability(mean=mean, var=var, goal=goal, radius=0.03)
    general = disc_probability(mean=mean[:, None], var=var[:, None], goal=goal, radius=0.03)
    assert np.array_equal(rows, general[:, 0])


def test_the_mode_probabilities_are_the_formulas(small_model) -> None:
    for m in small_model.actions_.values():
        mm = m.modes_
        z = m.inputs(np.array([0.2, -0.1]), bx.theta(m, bx.sobol_unit(512, len(m.names_), 3)))
        f = features((z - mm.centre_) / mm.spread_)
        a, odds = f @ mm.weights_.T, np.ones((len(z), len(mm.modes_)))
        for (i, j), cov in zip(mm.pairs_, mm.pair_cov_, strict=True):
            t = (a[:, i] - a[:, j]) / np.sqrt(
                1.0 + np.pi / 8 * np.maximum(((f @ cov) * f).sum(axis=1), 0.0))
            odds[:, i] += np.exp(-np.clip(t, -_EXP_MAX, _EXP_MAX))
            odds[:, j] += np.exp(np.clip(t, -_EXP_MAX, _EXP_MAX))
        plain = (1.0 / odds) / (1.0 / odds).sum(axis=1, keepdims=True)
        assert np.array_equal(mm.probs(z), plain if len(mm.modes_) > 1 else np.ones_like(a))
