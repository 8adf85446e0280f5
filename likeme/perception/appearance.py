"""Appearance: which kind an object is, from its colour and size.

Each kind of the domain gets a diagonal Gaussian over six features of its blob, fitted
from the robot's own exploration frames (where it knows what it put on the table):

    CIE L*a*b* colour of the object's visible pixels (median: robust to the hand's edge
    and to specular highlights), its height above the table [m], and the length and
    width of its top's box [m].

``predict_proba`` gives ``P(kind | features)`` with a uniform prior over kinds; when the
most probable kind is below ``min_p`` the guess is ``ambiguous``: the kinds cannot be
told apart from what the camera saw, and the imitation loop asks the person.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from likeme.base.errors import DataError, UnknownNameError
from likeme.base.files import load_json, read_bounded
from likeme.base.limits import duplicates
from likeme.perception.frames import Frame
from likeme.perception.segment import Blob
from likeme.perception.state import Detection

__all__ = ["FEATURES", "KindGuess", "AppearanceModel", "appearance_features",
           "read_appearance", "MAX_APPEARANCE_BYTES"]

FEATURES = ("L", "a", "b", "height_m", "length_m", "width_m")
#: Smallest standard deviation of each feature: L*a*b* units for colour (about the
#: shading change across a fruit), metres for sizes (about the depth noise of a
#: Kinect at 1 m, 3 mm). Keeps a kind seen few times from claiming a needle-thin model.
MIN_STD = np.array([4.0, 2.0, 2.0, 0.003, 0.003, 0.003])
#: Below this posterior the most probable kind is not decisive ("cannot tell apart").
DEFAULT_MIN_P = 0.9


def appearance_features(blob: Blob, detection: Detection, frame: Frame) -> np.ndarray:
    """``(6,)`` features (see ``FEATURES``) of one object's blob in one frame."""
    rgb = frame.color[blob.v, blob.u].reshape(-1, 1, 3)
    lab = cv2.cvtColor(rgb, cv2.COLOR_RGB2LAB).reshape(-1, 3).astype(float)
    # OpenCV's 8-bit Lab: L scaled to [0, 255], a and b offset by 128.
    colour = np.median(lab, axis=0) * np.array([100.0 / 255.0, 1.0, 1.0]) - [0.0, 128, 128]
    length, width = detection.size
    return np.array([*colour, detection.height, length, width], dtype=float)


@dataclass(frozen=True)
class KindGuess:
    """The kind of one object: the most probable ``kind``, its probability ``p``, all
    probabilities ``probs`` (kind -> p), and ``ambiguous`` (``p < min_p``)."""

    kind: str
    p: float
    probs: dict[str, float]
    ambiguous: bool


class AppearanceModel:
    """Per-kind diagonal Gaussians over :data:`FEATURES`.

    Attributes after ``fit``: ``means_`` and ``stds_`` (n_kinds, 6), ``counts_``
    (n_kinds,) samples per kind. A kind without samples is refused: its appearance is
    unknown, never silently uniform.
    """

    def __init__(self, *, kinds: Sequence[str], min_p: float = DEFAULT_MIN_P) -> None:
        self.kinds = kinds
        self.min_p = min_p

    def fit(self, features: np.ndarray, labels: Sequence[str]) -> AppearanceModel:
        """``features`` (n_samples, 6); ``labels`` the kind of each sample."""
        x = np.asarray(features, dtype=float)
        kinds = tuple(self.kinds)
        if x.ndim != 2 or x.shape[1] != len(FEATURES) or len(x) != len(labels):
            raise DataError(f"appearance: features must be (n, {len(FEATURES)}) with one "
                            f"label each, got {x.shape} and {len(labels)} labels")
        idx = np.array([_kind(kinds, k) for k in labels], dtype=np.int64)
        counts = np.bincount(idx, minlength=len(kinds))
        missing = [k for k, c in zip(kinds, counts, strict=True) if c == 0]
        if missing:
            raise DataError(f"appearance: no sample of kind {missing[0]!r}; every kind "
                            f"needs at least one (kinds: {', '.join(kinds)})")
        means = np.stack([x[idx == j].mean(axis=0) for j in range(len(kinds))])
        stds = np.stack([x[idx == j].std(axis=0) for j in range(len(kinds))])
        self.means_, self.stds_ = means, np.maximum(stds, MIN_STD)
        self.counts_ = counts
        return self

    def squared_z(self, features: np.ndarray) -> np.ndarray:
        """``(..., n_kinds, 6)`` squared z-score of features ``(..., 6)`` under each kind."""
        z = (np.asarray(features, dtype=float)[..., None, :] - self.means_) / self.stds_
        return z * z

    def predict_proba(self, features: np.ndarray) -> np.ndarray:
        """``(..., n_kinds)`` ``P(kind | features)`` for features ``(..., 6)``."""
        logp = -0.5 * self.squared_z(features).sum(axis=-1) - np.log(self.stds_).sum(axis=-1)
        logp -= logp.max(axis=-1, keepdims=True)
        p = np.exp(logp)
        return p / p.sum(axis=-1, keepdims=True)

    def guess(self, features: np.ndarray) -> KindGuess:
        """The kind of one object's features ``(6,)``."""
        p = self.predict_proba(features)
        j = int(np.argmax(p))
        kinds = tuple(self.kinds)
        return KindGuess(kind=kinds[j], p=float(p[j]),
                         probs={k: float(v) for k, v in zip(kinds, p, strict=True)},
                         ambiguous=bool(p[j] < self.min_p))

    def to_dict(self) -> dict[str, Any]:
        return {"kinds": list(self.kinds), "features": list(FEATURES), "min_p": self.min_p,
                "means": self.means_.tolist(), "stds": self.stds_.tolist(),
                "counts": self.counts_.tolist()}

    @classmethod
    def from_dict(cls, d: Any, *, where: str = "appearance") -> AppearanceModel:
        """Validate and rebuild from :meth:`to_dict`'s form (never pickle)."""
        try:
            kinds = [str(k) for k in d["kinds"]]
            means = np.asarray(d["means"], dtype=float)
            stds = np.asarray(d["stds"], dtype=float)
            counts = np.asarray(d["counts"], dtype=np.int64)
            min_p = d.get("min_p", DEFAULT_MIN_P)
            model = cls(kinds=kinds, min_p=min_p if isinstance(min_p, bool) else float(min_p))
        except (KeyError, TypeError, ValueError) as exc:
            raise DataError(f"{where}: not an appearance model ({exc})") from None
        shape = (len(kinds), len(FEATURES))
        if (list(d.get("features", [])) != list(FEATURES) or means.shape != shape
                or stds.shape != shape or counts.shape != (len(kinds),)
                or not np.isfinite(means).all() or not (stds > 0).all()):
            raise DataError(f"{where}: appearance tables must be {shape} over features "
                            f"{', '.join(FEATURES)} with positive deviations")
        _check_values(model, stds, counts, where)
        model.means_, model.stds_, model.counts_ = means, stds, counts
        return model

    def check_kinds(self, kinds: Sequence[str], *, where: str) -> None:
        """DataError naming ``where`` unless every kind of the model is one of ``kinds``
        (the domain's): the model's guesses must be names the domain knows."""
        unknown = [k for k in self.kinds if k not in kinds]
        if unknown:
            raise DataError(f"{where}: appearance of kind {unknown[0]!r}, which the domain "
                            f"does not have (kinds: {', '.join(kinds)}); fit it in this domain")


def _check_values(model: AppearanceModel, stds: np.ndarray, counts: np.ndarray,
                  where: str) -> None:
    """The scalar checks of a model read from a file: min_p a probability, kinds distinct,
    deviations at least MIN_STD (a smaller one, e.g. 1e-320, would make every z-score
    overflow), every kind with a sample."""
    if isinstance(model.min_p, bool) or not 0.0 <= model.min_p <= 1.0:
        raise DataError(f"{where}: min_p must be a probability in 0..1, got {model.min_p!r}")
    dup = duplicates(model.kinds)
    if dup or not all(model.kinds):
        raise DataError(f"{where}: kinds must be distinct names, got {list(model.kinds)!r}")
    low = ~np.isfinite(stds) | (stds < MIN_STD * (1 - 1e-9))
    if low.any():
        j, f = np.argwhere(low)[0]
        raise DataError(f"{where}: stds of kind {model.kinds[j]!r}, feature {FEATURES[f]!r} "
                        f"is {stds[j, f]!r}; at least {MIN_STD[f]:g} (and finite)")
    if (counts < 1).any():
        raise DataError(f"{where}: counts must be >= 1 (a kind without samples has no "
                        f"appearance), got {counts.tolist()}")


def _kind(kinds: tuple[str, ...], name: str) -> int:
    try:
        return kinds.index(name)
    except ValueError:
        raise UnknownNameError("kind", name, kinds, where="appearance") from None


#: An appearance file larger than this is refused before it is read [bytes] (a model is
#: two small tables per kind: a few kB even for hundreds of kinds).
MAX_APPEARANCE_BYTES = 1 << 20


def read_appearance(path: str | Path) -> AppearanceModel:
    """An appearance model file (``likeme fit-appearance --out``); DataError naming it."""
    text = read_bounded(path, limit=MAX_APPEARANCE_BYTES, what="appearance model")
    return AppearanceModel.from_dict(load_json(text, where=str(path)), where=str(path))
