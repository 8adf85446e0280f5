"""ContinuousModel: every (kind, parameterised action)'s self-model, learned and stored.

The model lives inside an ordinary model file (``likeme learn``'s ``"format":
"likeme-model"``, whose count model every command reads as before) under the key
``"continuous"``:

    {"format": "likeme-continuous", "version": 2, "spec": {... the domain file ...},
     "actions": [{"kind", "action", "start", "params", "end", "modes", "states",
                  "next_states", "mode_model": {"kind": "softmax", "l2": 1.0},
                  "gps": {mode: {signal, lengths, noise}}}]}

that is the training data and the fitted hyperparameters, never a pickle. Loading checks
every value (positions, parameters inside their ranges, modes, hyperparameters) and
rebuilds the GPs and the mode model without choosing their hyperparameters again.
Version 1 (``"mode_bandwidth"``: the kernel-smoothed mode frequency,
``likeme.continuous.modes``, in place of ``"mode_model"``) still loads, as it was learned.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from likeme.base.errors import DataError, LikemeError, ModelFileError
from likeme.base.files import load_json, read_bounded, write_atomic
from likeme.continuous.model import ActionModel, fit_action
from likeme.continuous.trials import (
    LEFT_TABLE,
    ActionTrials,
    parameterised,
    position,
    read_trials,
)
from likeme.core.learning.model import MAX_MODEL_BYTES, Model
from likeme.spec import DomainSpec
from likeme.spec.params import check_params

__all__ = ["ContinuousModel", "as_point", "learn_continuous", "load_continuous", "save_model",
           "FORMAT", "VERSION", "VERSIONS", "KEY"]

FORMAT = "likeme-continuous"
VERSION = 2
#: The versions this likeme reads.
VERSIONS = (1, 2)
#: The key of the continuous model inside a model file.
KEY = "continuous"


@dataclass(frozen=True)
class ContinuousModel:
    """spec: the domain (geometry and ranges); actions_: (kind, action) -> ActionModel."""

    spec: DomainSpec
    actions_: dict[tuple[str, str], ActionModel]

    def for_kind(self, kind: str) -> list[ActionModel]:
        """The kind's action models in domain order."""
        return [m for (k, _), m in self.actions_.items() if k == kind]

    def on_table(self, point: Any, *, name: str) -> np.ndarray:
        """``point`` as a (2,) position [m] on the table; else a DataError naming ``name``
        and the value and the table's extent."""
        xy = as_point(point, name=name)
        if not bool(self.spec.geometry.contains(xy)):
            lo_x, hi_x, lo_y, hi_y = self.spec.geometry.bounds()
            raise DataError(f"{name} ({xy[0]:g}, {xy[1]:g}) is off the table (x in "
                            f"[{lo_x:g}, {hi_x:g}], y in [{lo_y:g}, {hi_y:g}] m): the "
                            "continuous model's positions lie on the table (an end off it "
                            "is a region goal, the count model's)")
        return xy

    def to_dict(self) -> dict[str, Any]:
        return {"format": FORMAT, "version": VERSION, "spec": self.spec.to_dict(),
                "actions": [m.to_dict() for m in self.actions_.values()]}


def as_point(point: Any, *, name: str) -> np.ndarray:
    """``point`` as a finite (2,) position [m]; else a DataError naming ``name``."""
    try:
        xy = np.asarray(point, dtype=float)
    except (TypeError, ValueError):
        xy = np.full(1, math.nan)
    if xy.shape != (2,) or not np.isfinite(xy).all():
        raise DataError(f"{name} {point!r}: give a finite position [x, y] in metres")
    return xy


def _order(spec: DomainSpec, keys: Any) -> list[tuple[str, str]]:
    d = spec.domain
    return sorted(keys, key=lambda k: (d.kinds.index(k[0]), d.actions.index(k[1])))


def learn_continuous(path: str | Path, spec: DomainSpec) -> ContinuousModel | None:
    """The continuous model of the log's parameterised trials; None when it has none."""
    trials = read_trials(path, spec)
    if not trials:
        return None
    radius = spec.geometry.radius
    models = {k: fit_action(trials[k], ranges=dict(spec.actions[k[1]].ranges), radius=radius)
              for k in _order(spec, trials)}
    return ContinuousModel(spec, models)


def save_model(path: str | Path, *, counts: Model, continuous: ContinuousModel | None) -> None:
    """Write the count model's file with the continuous model inside it (``KEY``),
    atomically; None: exactly the count model's file."""
    if continuous is None:
        counts.save(path)
        return
    data = {**counts.to_dict(), KEY: continuous.to_dict()}
    write_atomic(Path(path), json.dumps(data, separators=(",", ":")) + "\n",
                 error=ModelFileError, what="model")


def load_continuous(path: str | Path) -> ContinuousModel | None:
    """The continuous model inside the model file at ``path`` (None: it has none)."""
    text = read_bounded(path, limit=MAX_MODEL_BYTES, error=ModelFileError, what="model file")
    data = load_json(text, where=str(path), error=ModelFileError)
    raw = data.get(KEY) if isinstance(data, dict) else None
    if raw is None:
        return None
    try:
        return from_dict(raw, where=f"{path}: {KEY}")
    except LikemeError as exc:
        raise ModelFileError(str(exc)) from None


def from_dict(raw: Any, *, where: str) -> ContinuousModel:
    """Validate and rebuild; errors name ``where`` and the bad entry."""
    if not isinstance(raw, dict) or raw.get("format") != FORMAT:
        raise ModelFileError(f"{where}: not a continuous model (no \"format\": \"{FORMAT}\")")
    version = raw.get("version")
    if version not in VERSIONS or isinstance(version, bool):
        raise ModelFileError(f"{where}: unsupported version {version!r}; this likeme reads "
                             f"versions {', '.join(map(str, VERSIONS))}")
    spec = DomainSpec.from_dict(raw.get("spec"), where=f"{where}.spec")
    entries = raw.get("actions")
    if not isinstance(entries, list):
        raise ModelFileError(f"{where}.actions: must be a list")
    models = {}
    for i, e in enumerate(entries):
        m = _entry(e, spec, f"{where}.actions[{i}]", int(version))
        models[(m.kind, m.action)] = m
    return ContinuousModel(spec, models)


def _entry(e: Any, spec: DomainSpec, where: str, version: int) -> ActionModel:
    keys = ("kind", "action", "start", "params", "end", "modes", "states", "next_states",
            "mode_bandwidth" if version == 1 else "mode_model", "gps")
    if not isinstance(e, dict) or any(k not in e for k in keys):
        raise ModelFileError(f"{where}: needs the keys {', '.join(keys)}")
    kind, action = e["kind"], e["action"]
    if kind not in spec.domain.kinds:
        raise ModelFileError(f"{where}: kind {kind!r} is not one of {', '.join(spec.domain.kinds)}")
    acts = parameterised(spec)
    if action not in acts:
        raise ModelFileError(f"{where}: action {action!r} is not a parameterised action "
                             f"({', '.join(acts)})")
    ranges = dict(acts[action].ranges)
    n = len(e["start"]) if isinstance(e["start"], list) else -1
    if n < 1 or any(not isinstance(e[k], list) or len(e[k]) != n
                    for k in ("params", "end", "modes", "states", "next_states")):
        raise ModelFileError(f"{where}: start, params, end, modes, states and next_states "
                             "must be lists of one length >= 1")
    start = [position(f"{where}.start[{j}]", "start", s) for j, s in enumerate(e["start"])]
    params = [check_params(f"{where}.params[{j}]", action, ranges, dict(zip(ranges, p,
              strict=False)) if isinstance(p, list) and len(p) == len(ranges) else p)
              for j, p in enumerate(e["params"])]
    end = [(math.nan, math.nan) if x is None else position(f"{where}.end[{j}]", "end", x)
           for j, x in enumerate(e["end"])]
    modes = tuple(str(m) for m in e["modes"])
    trials = ActionTrials(kind, action, np.array(start), np.array(params).reshape(n, -1),
                          np.array(end), modes, tuple(map(str, e["states"])),
                          tuple(map(str, e["next_states"])), tuple(range(n)))
    hyper = _hyper(e["gps"], modes, 2 + len(ranges), where)
    return fit_action(trials, ranges=ranges, radius=spec.geometry.radius, hyper=hyper,
                      mode_model=_mode_model(e, version, where))


def _mode_model(e: dict[str, Any], version: int, where: str) -> dict[str, Any]:
    if version == 1:
        bw = e["mode_bandwidth"]
        if bw is not None and not _pos(bw):
            raise ModelFileError(f"{where}.mode_bandwidth: must be a positive number or "
                                 f"null, got {bw!r}")
        return {"kind": "kernel", "bandwidth": bw}
    raw = e["mode_model"]
    ok = isinstance(raw, dict) and (
        (raw.get("kind") == "softmax" and _pos(raw.get("l2")))
        or (raw.get("kind") == "kernel" and (raw.get("bandwidth") is None
                                             or _pos(raw.get("bandwidth")))))
    if not ok:
        raise ModelFileError(f"{where}.mode_model: must be {{\"kind\": \"softmax\", "
                             f"\"l2\": a positive number}}, got {json.dumps(raw)[:60]}")
    return dict(raw)


def _hyper(raw: Any, modes: tuple[str, ...], dim: int, where: str) -> dict[str, Any]:
    need = [m for m in dict.fromkeys(modes) if m != LEFT_TABLE]
    if not isinstance(raw, dict) or sorted(raw) != sorted(need):
        raise ModelFileError(f"{where}.gps: needs one entry per mode with positions: "
                             f"{', '.join(need)}")
    for m, h in raw.items():
        ok = (isinstance(h, dict) and all(_pos(h.get(k)) for k in ("signal", "noise"))
              and isinstance(h.get("lengths"), list) and len(h["lengths"]) == dim
              and all(_pos(x) for x in h["lengths"]))
        if not ok:
            raise ModelFileError(f"{where}.gps.{m}: needs positive finite signal, noise and "
                                 f"{dim} lengths")
    return raw


def _pos(x: Any) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x) and x > 0
