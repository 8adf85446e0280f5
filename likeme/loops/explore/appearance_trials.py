"""Fitting the appearance model from the robot's own frames: it knows what it put on the
table.

One sampler, two sources of frames:

- during exploration (``likeme explore --appearance``): each trial's first frame, before
  the action, with the objects the robot laid out (the tried one and any distractors);
  the features go into the trial's log record (``"appearance"``) and ``samples_from_log``
  reads them back (``likeme fit-appearance --log LOG``);
- a pass of its own (``collect_appearance``, ``likeme fit-appearance`` without ``--log``):
  each kind in each start state ``trials`` times, one frame each.

In both, :func:`labelled_features` measures every blob's colour and size
(``likeme.perception.appearance.FEATURES``) and labels a region's blobs with a kind only
where the robot knows which is which: as many blobs as objects it put in that region,
all of one kind. Frames where nothing can be labelled (an object off the table, out of
view; two kinds side by side) are counted in ``missed``. ``fit_appearance`` fits the
per-kind Gaussians (``AppearanceModel.fit``, the one fitter) on either.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from likeme.base.errors import DataError
from likeme.loops.explore.log import read_log
from likeme.perception.appearance import DEFAULT_MIN_P, FEATURES, AppearanceModel
from likeme.perception.appearance import appearance_features as _features
from likeme.perception.background import Background
from likeme.perception.frames import Frame
from likeme.perception.merge import split_touching
from likeme.perception.segment import segment
from likeme.perception.skin import SkinModel
from likeme.perception.state import describe_blob
from likeme.robot import Robot

__all__ = ["AppearanceSamples", "collect_appearance", "fit_appearance", "labelled_features",
           "samples_from_log", "MAX_TRIALS", "RECORD_KEY"]

#: At most this many frames per (kind, start state): a Gaussian needs tens, not more.
MAX_TRIALS = 1000
#: The key of an exploration record's appearance samples: [{"kind", "features"}, ...].
RECORD_KEY = "appearance"
_NAME = "object"


@dataclass(frozen=True)
class AppearanceSamples:
    """features (n, 6) and their kinds (n,); missed: frames with no object labelled."""

    features: np.ndarray
    labels: tuple[str, ...]
    missed: int

    def fit(self, kinds: Any, *, min_p: float = DEFAULT_MIN_P) -> AppearanceModel:
        """The AppearanceModel of ``kinds`` on these samples."""
        return AppearanceModel(kinds=kinds, min_p=min_p).fit(self.features, self.labels)


def labelled_features(frame: Frame, *, camera: Any, background: Background, domain: Any,
                      placed: Mapping[str, tuple[str, str]]) -> list[tuple[str, np.ndarray]]:
    """(kind, (6,) features) of each blob whose kind the robot knows (see the module);
    ``placed``: name -> (kind, state) of what it put on the table."""
    seg = segment(frame, camera=camera, background=background,
                  skin=SkinModel.for_camera(camera.extra), table=domain.table)
    blobs = list(seg.blobs)
    if len(blobs) < len(placed):
        blobs = [p for b in blobs for p in split_touching(b, frame.color[b.v, b.u])]
    dets = [describe_blob(b, domain=domain) for b in blobs]
    out = []
    for state in sorted({s for _, s in placed.values()}):
        kinds = {k for k, s in placed.values() if s == state}
        here = [j for j, d in enumerate(dets) if d.state == state]
        n = sum(s == state for _, s in placed.values())
        if len(kinds) == 1 and len(here) == n:
            out += [(next(iter(kinds)), _features(blobs[j], dets[j], frame)) for j in here]
    return out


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
                placed = {_NAME: (kind, state)}
                robot.reset(placed, seed=int(next(seeds)))
                got = labelled_features(robot.observe(), camera=robot.camera,
                                        background=background, domain=spec, placed=placed)
                missed += not got
                rows += [x for _, x in got]
                labels += [k for k, _ in got]
    x = np.array(rows, dtype=float).reshape(-1, len(FEATURES))
    return AppearanceSamples(features=x, labels=tuple(labels), missed=missed)


def fit_appearance(robot: Robot, *, trials: int, seed: int = 0,
                   min_p: float = DEFAULT_MIN_P) -> AppearanceModel:
    """The AppearanceModel of the robot's kinds from its own frames."""
    samples = collect_appearance(robot, trials=trials, seed=seed)
    return samples.fit(robot.domain.domain.kinds, min_p=min_p)


def samples_from_log(path: str | Path, kinds: Any) -> AppearanceSamples:
    """The appearance samples an exploration log's records carry (``RECORD_KEY``);
    DataError naming the line of a malformed one, or the log when it has none (explored
    without ``--appearance``)."""
    contents = read_log(path)
    rows, labels, missed = [], [], 0
    for record, line in zip(contents.records, contents.lines, strict=True):
        entries = record.get(RECORD_KEY)
        if entries is None:
            continue
        missed += not entries
        for entry in entries if isinstance(entries, list) else [None]:
            kind, x = _entry(entry, kinds, f"{path}:{line}")
            rows.append(x)
            labels.append(kind)
    if not rows:
        raise DataError(f"{path}: no appearance samples in the log; explore with "
                        "--appearance, or run likeme fit-appearance without --log")
    return AppearanceSamples(features=np.array(rows), labels=tuple(labels), missed=missed)


def _entry(entry: Any, kinds: Any, where: str) -> tuple[str, np.ndarray]:
    try:
        kind, x = entry["kind"], np.asarray(entry["features"], dtype=float)
    except (TypeError, KeyError, ValueError):
        raise DataError(f"{where}: {RECORD_KEY!r} entries must be {{\"kind\": KIND, "
                        f"\"features\": [{len(FEATURES)} numbers]}}") from None
    if kind not in tuple(kinds):
        raise DataError(f"{where}: appearance sample of unknown kind {kind!r}; valid: "
                        f"{', '.join(kinds)}")
    if x.shape != (len(FEATURES),) or not np.isfinite(x).all():
        raise DataError(f"{where}: appearance features must be {len(FEATURES)} finite "
                        f"numbers ({', '.join(FEATURES)})")
    return str(kind), x
