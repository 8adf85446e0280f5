"""How alike a domain's kinds are, from what the domain file says of them: mass, size,
shape and colour. The weights ``w_kj`` of the shared prior across kinds
(likeme.core.learning.shared_prior): a kind's prior mean leans on the kinds most like it.

Each kind is a point of features, each divided by its named scale (so one unit is "a
clear difference"):

- mass: ``log(mass)`` over MASS_LOG_SCALE (a factor of 2);
- size: ``log`` of the three half-extents of its bounding box, sorted, over
  SIZE_LOG_SCALE (a factor of 2), so a kind turned on its side is the same size;
- shape: the share of its volume in each MuJoCo primitive type (box, cylinder, sphere,
  capsule, ellipsoid), over SHAPE_SCALE;
- colour: RGB over COLOUR_SCALE.

The likeness of two kinds is ``exp(-d² / (2 width²))`` (``d`` the distance of their
points, ``width`` in feature units: DEFAULT_WIDTH; ``similarity_of``). The weights the
shared prior gets (``kind_similarity``) are each kind's likenesses divided by that of the
other kind most like it, so that kind weighs 1 and only *how much more* alike one kind is
than another counts: weights all well below 1 would shrink the other kinds' counts toward
the prior mean's pseudo-count and make the prior vaguer rather than more selective. A feature one of
two kinds does not have (the size and shape of a kind built from an MJCF file or a
mesh) is left out of their distance. A domain whose kinds say nothing of themselves (a
names-only file) has no similarity: every weight is then 1 (``None``), which is the
shared prior's default. No kind name is special: only the numbers count.

``--prior shared-alike`` (``learn``) and ``--belief shared-alike`` (``explore``) ask for the
shared prior with these weights; the model file records the weights, so ``infer``,
``evaluate`` and ``imitate`` decide with them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from likeme.base.errors import DataError
from likeme.base.limits import MAX_PRIOR
from likeme.core.learning.aimed_prior import AIMED
from likeme.core.learning.shared_prior import SHARED
from likeme.core.learning.tilted_prior import SHARED_TILT
from likeme.core.learning.transitions import check_model_prior
from likeme.spec.domain_spec import DomainSpec
from likeme.spec.kinds import PRIMITIVES, KindSpec

__all__ = ["SHARED_ALIKE", "check_alike_prior", "resolve_alike", "MASS_LOG_SCALE",
           "SIZE_LOG_SCALE", "SHAPE_SCALE", "COLOUR_SCALE", "DEFAULT_WIDTH", "kind_features",
           "similarity_of", "kind_similarity"]

#: The ``--prior`` / ``--belief`` value of the shared prior weighted by the kinds' likeness.
SHARED_ALIKE = "shared-alike"
#: One unit of mass difference: a factor of 2 [log kg].
MASS_LOG_SCALE = math.log(2.0)
#: One unit of size difference: a factor of 2 in a half-extent [log m].
SIZE_LOG_SCALE = math.log(2.0)
#: One unit of shape difference: all of the volume in another primitive type [share].
SHAPE_SCALE = 1.0
#: One unit of colour difference: half the RGB cube's edge [RGB, 0..1].
COLOUR_SCALE = 0.5
#: The kernel's width [feature units]: kinds one unit apart weigh exp(-1/2) = 0.61.
DEFAULT_WIDTH = 1.0


def kind_features(kind: KindSpec) -> dict[str, np.ndarray]:
    """Feature name -> scaled values of one kind (see the module); ``size`` and ``shape``
    only for a kind built from primitives."""
    out = {"mass": np.array([math.log(kind.mass) / MASS_LOG_SCALE]),
           "colour": np.asarray(kind.rgba[:3], dtype=np.float64) / COLOUR_SCALE}
    if kind.geoms:
        half = np.sort(np.asarray(kind.half_extent, dtype=np.float64))
        out["size"] = np.log(half) / SIZE_LOG_SCALE
        volume = {t: 0.0 for t in PRIMITIVES}
        for g in kind.geoms:
            volume[g.type] += g.volume
        share = np.array([volume[t] for t in PRIMITIVES]) / sum(volume.values())
        out["shape"] = share / SHAPE_SCALE
    return out


def similarity_of(kinds: Sequence[KindSpec], *, width: float = DEFAULT_WIDTH) -> np.ndarray:
    """``(K, K)`` weights in (0, 1] of ``kinds`` (see the module), 1 on the diagonal."""
    if not (isinstance(width, (int, float)) and math.isfinite(width) and width > 0):
        raise DataError(f"similarity width must be a finite number > 0, got {width!r}")
    feats = [kind_features(k) for k in kinds]
    n = len(feats)
    w = np.ones((n, n))
    for i in range(n):
        for j in range(i + 1, n):
            shared = sorted(set(feats[i]) & set(feats[j]))
            d2 = sum(float(np.sum((feats[i][f] - feats[j][f]) ** 2)) for f in shared)
            w[i, j] = w[j, i] = math.exp(-d2 / (2.0 * width ** 2))
    return w


def kind_similarity(spec: DomainSpec, *, width: float = DEFAULT_WIDTH) -> np.ndarray | None:
    """``(K, K)`` weights of the domain's kinds, in domain order: row ``k`` the likeness of
    every kind to ``k`` over that of the kind most like ``k`` (1 on the diagonal; see the
    module), or None when a kind has no definition in the file (a names-only domain: every
    weight 1)."""
    names = spec.domain.kinds
    if not all(k in spec.kinds for k in names):
        return None
    w = similarity_of([spec.kinds[k] for k in names], width=width)
    if len(names) < 2:
        return w
    off = np.where(np.eye(len(names), dtype=bool), 0.0, w)
    out = w / off.max(axis=1, keepdims=True)
    np.fill_diagonal(out, 1.0)
    return out


def check_alike_prior(value: object, *, flag: str) -> float | str:
    """A model's prior (check_model_prior) or SHARED_ALIKE, or DataError naming ``flag`` and
    every choice."""
    if value == SHARED_ALIKE:
        return SHARED_ALIKE
    try:
        return check_model_prior(value, flag=flag)
    except DataError:
        raise DataError(f"{flag} must be a number in 0..{MAX_PRIOR:.0f}, {AIMED}, {SHARED}, "
                        f"{SHARED_TILT} or {SHARED_ALIKE}, got {value!r}") from None


def resolve_alike(prior: float | str, spec: DomainSpec
                  ) -> tuple[float | str, np.ndarray | None]:
    """``(prior, similarity)`` a model or a belief is fitted with: SHARED_ALIKE is the shared
    prior weighted by the domain's kind similarity (``kind_similarity``; every weight 1 for
    a names-only domain), any other value is itself with no weights."""
    if prior != SHARED_ALIKE:
        return prior, None
    return SHARED, kind_similarity(spec)
