"""Kinds told apart by colour and size, fitted on ray-cast frames of each kind alone."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from likeme.core import DataError
from likeme.perception.appearance import FEATURES, AppearanceModel, appearance_features
from likeme.perception.segment import segment
from likeme.perception.skin import SkinModel
from likeme.perception.state import describe_blob
from likeme.perception.synthetic import render
from likeme.spec import load_domain
from tests.perception.perception_scenes import CHICKEN, LEMON, PEAR

KINDS = {"k_pear": PEAR, "k_lemon": LEMON, "k_chicken": CHICKEN}


def _features(camera, background, shape, rng) -> np.ndarray:
    x, y = rng.uniform(-0.3, 0.3, size=2)
    moved = replace(shape, centre=(float(x), float(y), shape.centre[2]),
                    yaw=float(rng.uniform(-np.pi, np.pi)))
    frame = render(camera, [moved], rng=rng, noise_mm=2.0, dropout=0.01)
    seg = segment(frame, camera=camera, background=background, skin=SkinModel.default())
    assert len(seg.blobs) == 1
    det = describe_blob(seg.blobs[0], domain=load_domain(None))
    return appearance_features(seg.blobs[0], det, frame)


@pytest.fixture(scope="module")
def samples(camera, background):
    rng = np.random.default_rng(7)
    feats, labels = [], []
    for _ in range(6):
        for name, shape in KINDS.items():
            feats.append(_features(camera, background, shape, rng))
            labels.append(name)
    return np.array(feats), labels


def test_kinds_are_told_apart(samples, camera, background) -> None:
    feats, labels = samples
    model = AppearanceModel(kinds=list(KINDS)).fit(feats[:9], labels[:9])
    rng = np.random.default_rng(11)
    for name, shape in KINDS.items():
        guess = model.guess(_features(camera, background, shape, rng))
        assert guess.kind == name and not guess.ambiguous and guess.p > 0.99


def test_identical_kinds_are_ambiguous(samples) -> None:
    feats, labels = samples
    twin = [f"{lab}_twin" if lab == "k_pear" else lab for lab in labels[:9]]
    both = AppearanceModel(kinds=[*KINDS, "k_pear_twin"]).fit(
        np.concatenate([feats[:9], feats[:9]]), labels[:9] + twin)
    guess = both.guess(feats[9])  # a pear
    assert guess.ambiguous and {guess.kind} <= {"k_pear", "k_pear_twin"}
    assert guess.probs["k_pear"] == pytest.approx(guess.probs["k_pear_twin"])


def test_round_trip_and_errors(samples) -> None:
    feats, labels = samples
    model = AppearanceModel(kinds=list(KINDS)).fit(feats, labels)
    again = AppearanceModel.from_dict(model.to_dict())
    assert np.array_equal(again.predict_proba(feats), model.predict_proba(feats))
    with pytest.raises(DataError, match="no sample of kind 'k_mug'"):
        AppearanceModel(kinds=[*KINDS, "k_mug"]).fit(feats, labels)
    with pytest.raises(DataError, match="appearance tables"):
        AppearanceModel.from_dict({**model.to_dict(), "features": list(FEATURES[:3])})
