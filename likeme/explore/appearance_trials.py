"""Fitting the appearance model from the robot's own frames: it knows what it put down.

``collect_appearance`` resets each kind of the domain in each start state ``trials``
times (a seeded pose each time), takes one frame and measures the object's colour and
size (``likeme.perception.appearance.FEATURES``); ``fit_appearance`` fits the per-kind
Gaussians on them. A start state whose object the camera cannot see (e.g. off the table)
gives no sample and is counted in ``missed``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from likeme.core.errors import DataError, FrameError
from likeme.perception.appearance import DEFAULT_MIN_P, FEATURES, AppearanceModel
from likeme.perception.background import Background
from likeme.perception.scene_watch import object_features
from likeme.robot import Robot

__all__ = ["AppearanceSamples", "collect_appearance", "fit_appearance", "MAX_TRIALS"]

#: At most this many frames per (kind, start state): a Gaussian needs tens, not more.
MAX_TRIALS = 1000
_NAME = "object"


@dataclass(frozen=True)
class AppearanceSamples:
    """features (n, 6) and their kinds (n,); missed: frames with no object seen."""

    features: np.ndarray
    labels: tuple[str, ...]
    missed: int


def collect_appearance(robot: Robot, *, trials: int, seed: int = 0) -> AppearanceSamples:
    """Measure every kind in every start state ``trials`` times (see the module)."""
    if not 1 <= trials <= MAX_TRIALS:
        raise DataError(f"appearance: trials must be in 1..{MAX_TRIALS}, got {trials}")
    spec = robot.domain
    dom = spec.domain
    starts = dom.start_states or dom.states
    robot.reset({}, seed=seed)
    background = Background.from_frames([robot.observe_background()])
    seeds = iter(np.random.SeedSequence(seed).generate_state(
        len(dom.kinds) * len(starts) * trials))
    rows, labels, missed = [], [], 0
    for kind in dom.kinds:
        for state in starts:
            for _ in range(trials):
                robot.reset({_NAME: (kind, state)}, seed=int(next(seeds)))
                try:
                    rows.append(object_features(robot.observe(), recording_camera=robot.camera,
                                                background=background, centroid=None,
                                                domain=spec))
                except FrameError:
                    missed += 1
                    continue
                labels.append(kind)
    x = np.array(rows, dtype=float).reshape(-1, len(FEATURES))
    return AppearanceSamples(features=x, labels=tuple(labels), missed=missed)


def fit_appearance(robot: Robot, *, trials: int, seed: int = 0,
                   min_p: float = DEFAULT_MIN_P) -> AppearanceModel:
    """The AppearanceModel of the robot's kinds from its own frames."""
    samples = collect_appearance(robot, trials=trials, seed=seed)
    model = AppearanceModel(kinds=robot.domain.domain.kinds, min_p=min_p)
    return model.fit(samples.features, samples.labels)
