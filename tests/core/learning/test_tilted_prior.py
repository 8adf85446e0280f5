"""The tilted shared prior: no tilt is the shared prior bit for bit, the fitted tilt raises
the kind's own evidence (computed here draw by draw, the Pólya urn) and maximises it with
its Gaussian prior, the tilt is a shift of the aim's logit, and a model with it saved,
loaded and explored with."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from likeme.core import Domain, Model, load_model
from likeme.core.learning.aimed_prior import aims
from likeme.core.learning.shared_prior import SHARED, fit_shared
from likeme.core.learning.tilted_prior import (
    DELTA_RANGE,
    DELTA_SCALE,
    SHARED_TILT,
    action_motions,
    fit_tilted,
    tilt_mean,
)
from likeme.loops.explore.belief import belief_pseudocounts
from tests.core.learning.polya import polya_log

DOMAIN = Domain.default()
AIM, MOTION = aims(DOMAIN), action_motions(DOMAIN)

tables = st.lists(st.integers(0, 4), min_size=int(np.prod(DOMAIN.shape)),
                  max_size=int(np.prod(DOMAIN.shape))).map(
                      lambda v: np.array(v).reshape(DOMAIN.shape))

def _kind_motion_evidence(counts, prior, k: int, u: int, delta: float) -> float:
    """The evidence of kind k's own rows of motion u under the tilt ``delta``, row by row."""
    d = prior.delta_.copy()
    d[k, u] = delta
    mean = prior.mean(d)
    total = 0.0
    for s, a in zip(*np.nonzero(prior.tilted_[k]), strict=True):
        if MOTION[a] == u:
            total += polya_log(counts[k, s, a], prior.strength_[a] * mean[k, s, a])
    return total


def test_every_action_has_the_motion_the_domain_mimics_with():
    for a, u in enumerate(MOTION):
        assert u >= 0
        assert DOMAIN.mimic(motion=DOMAIN.motions[u], final=DOMAIN.states[AIM[a]]) == \
            DOMAIN.actions[a]


@settings(max_examples=40, deadline=None)
@given(counts=tables)
def test_no_tilt_is_the_shared_prior_bit_for_bit(counts):
    prior = fit_tilted(counts, aim=AIM, motion=MOTION)
    shared = fit_shared(counts)
    zero = np.zeros_like(prior.delta_)
    for base in (0.0, 0.5):
        assert np.array_equal(prior.pseudocounts(base=base, delta=zero),
                              shared.pseudocounts(base=base))
    assert np.array_equal(prior.mean(zero), shared.mean_)
    assert np.array_equal(prior.strength_, shared.strength_, equal_nan=True)


@settings(max_examples=25, deadline=None)
@given(counts=tables)
def test_the_fitted_tilt_raises_the_kinds_evidence_and_maximises_it(counts):
    prior = fit_tilted(counts, aim=AIM, motion=MOTION)
    for k in range(DOMAIN.shape[0]):
        for u in range(prior.delta_.shape[1]):
            delta = prior.delta_[k, u]

            def objective(x: float, k: int = k, u: int = u) -> float:
                return (_kind_motion_evidence(counts, prior, k, u, x)
                        - 0.5 * (x / DELTA_SCALE) ** 2)

            assert _kind_motion_evidence(counts, prior, k, u, delta) >= \
                _kind_motion_evidence(counts, prior, k, u, 0.0) - 1e-9
            best = objective(delta)
            for x in np.linspace(-DELTA_RANGE, DELTA_RANGE, 161):
                assert best >= objective(x) - 1e-6


def test_the_tilt_shifts_the_aims_logit_and_keeps_the_rest_in_proportion():
    mean = np.array([[0.2, 0.5, 0.3], [0.6, 0.1, 0.3], [1.0, 0.0, 0.0], [0.0, 0.4, 0.6]])
    aim = np.array([1, 0, 0, 0])
    delta = np.array([1.5, -2.0, 3.0, 3.0])
    out = tilt_mean(mean, aim, delta)
    assert np.allclose(out.sum(axis=-1), 1.0)
    logit = np.log(out[:2, [1, 0]].diagonal() / (1 - out[:2, [1, 0]].diagonal()))
    assert np.allclose(logit, np.log([0.5 / 0.5, 0.6 / 0.4]) + delta[:2])
    assert out[0, 0] / out[0, 2] == pytest.approx(0.2 / 0.3)
    assert np.array_equal(out[2], mean[2]) and np.array_equal(out[3], mean[3])  # 1 and 0 stay
    assert np.array_equal(tilt_mean(mean, aim, np.zeros(4)), mean)


def _counts() -> np.ndarray:
    """Two kinds that rarely reach an aim, a third that mostly does (3 trials a row)."""
    rng = np.random.default_rng(5)
    c = np.zeros(DOMAIN.shape, dtype=np.int64)
    for k, hit in enumerate((0.3, 0.35, 0.9)):
        n = 3 if k == 2 else 30
        for s in range(DOMAIN.shape[1]):
            for a in range(DOMAIN.shape[2]):
                p = np.full(DOMAIN.shape[1], (1 - hit) / (DOMAIN.shape[1] - 1))
                p[AIM[a]] = hit if AIM[a] != s else 1.0 - (1 - hit) / 2
                c[k, s, a] = rng.multinomial(n, p / p.sum())
    return c


def test_a_kind_better_at_its_motions_than_the_others_gets_a_positive_tilt():
    c = _counts()
    prior = fit_tilted(c, aim=AIM, motion=MOTION)
    assert (prior.delta_[2] > 0.5).all()
    tilted = Model.from_counts(c, DOMAIN, SHARED_TILT).transitions
    plain = Model.from_counts(c, DOMAIN, SHARED).transitions
    rows = prior.tilted_[2]
    aim_of = np.broadcast_to(AIM, rows.shape)[rows]
    at = np.arange(len(aim_of))
    assert (tilted.probs_[2][rows][at, aim_of] > plain.probs_[2][rows][at, aim_of]).all()
    assert np.array_equal(tilted.explored_, plain.explored_)


def test_a_tilted_model_file_records_it_and_loads(tmp_path):
    model = Model.from_counts(_counts(), DOMAIN, SHARED_TILT)
    model.save(tmp_path / "m.json")
    again = load_model(tmp_path / "m.json")
    assert model.to_dict()["version"] == 2 and again.prior == SHARED_TILT
    assert np.array_equal(again.transitions.probs_, model.transitions.probs_)


def test_the_tilted_belief_is_the_shared_one_without_motions():
    c = _counts()
    kw = {"aims": AIM, "base": 0.5}
    shared = belief_pseudocounts(SHARED, c, **kw)
    assert np.array_equal(belief_pseudocounts(SHARED_TILT, c, **kw), shared)
    tilted = belief_pseudocounts(SHARED_TILT, c, motions=MOTION, **kw)
    assert not np.array_equal(tilted, shared)
    assert np.allclose(np.asarray(tilted).sum(axis=-1), np.asarray(shared).sum(axis=-1))
