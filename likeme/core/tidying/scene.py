"""Scene: the objects on the table, where each started and where the person left it.

A scene file is JSON; kinds and states are names of the model's domain (here ``S1`` and
``S2`` stand for two of its states, e.g. the paper's left and right)::

    {"objects": [{"name": "a", "kind": "pear", "initial": "S1", "final": "S2"},
                 {"name": "b", "kind": "lemon", "initial": "S2"}]}

``final`` omitted (or equal to ``initial``) is an object the person did not move.
``likeme watch --json`` on a multi-move recording prints one that ``likeme infer --scene``
accepts.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from likeme.base.errors import DataError
from likeme.base.files import load_json, read_bounded
from likeme.core.domain import Domain

__all__ = ["SceneObject", "Scene", "MAX_SCENE_BYTES", "MAX_SCENE_OBJECTS"]

#: A scene file larger than this is refused before it is read [bytes] (a table holds tens
#: of objects; 1 MiB is thousands of lines of them).
MAX_SCENE_BYTES = 1 << 20
#: At most this many objects in one scene (far beyond a table's; bounds the work).
MAX_SCENE_OBJECTS = 1000
_OBJECT_KEYS = ("name", "kind", "initial", "final")
#: What ``likeme watch --json`` adds to a scene: read, never used by inference.
_WATCH_OBJECT_KEYS = ("id", "motion", "kind_p", "ambiguous", "moved_at", "centroid_start",
                      "centroid_end", "max_lift", "seen_at_end", "track", "confidence",
                      "uncertain", "doubts", "cues")
_WATCH_SCENE_KEYS = ("moves", "frames_used", "frames_skipped", "hand_frames", "uncertain",
                     "warnings")


@dataclass(frozen=True)
class SceneObject:
    """One object: its name, kind, state before the demonstration and after it."""

    name: str
    kind: str
    initial: str
    final: str

    @property
    def moved(self) -> bool:
        return self.initial != self.final


def _text(obj: Mapping[str, Any], key: str, where: str) -> str:
    value = obj.get(key)
    if not isinstance(value, str) or not value:
        raise DataError(f"{where}: {key!r} must be a non-empty string, got {value!r}")
    return value


def _object(obj: Any, domain: Domain, where: str) -> SceneObject:
    if not isinstance(obj, Mapping):
        raise DataError(f"{where}: an object must be a JSON object, got {type(obj).__name__}")
    unknown = sorted(set(obj) - set(_OBJECT_KEYS) - set(_WATCH_OBJECT_KEYS))
    if unknown:
        raise DataError(f"{where}: unknown key {unknown[0]!r}; valid: "
                        f"{', '.join(_OBJECT_KEYS + _WATCH_OBJECT_KEYS)}")
    if "kind" in obj and obj["kind"] is None:
        raise DataError(f"{where}: kind unknown (watched without --appearance); give it")
    name, kind, initial = (_text(obj, k, where) for k in ("name", "kind", "initial"))
    final = _text(obj, "final", where) if obj.get("final") is not None else initial
    domain.index("kind", kind, where=f"{where} ({name})")
    for state in (initial, final):
        domain.index("state", state, where=f"{where} ({name})")
    return SceneObject(name=name, kind=kind, initial=initial, final=final)


@dataclass(frozen=True)
class Scene:
    """Objects on one table, in order. Arrays (n_objects,) of domain indices:
    ``kinds``, ``initial``, ``final``."""

    domain: Domain
    objects: tuple[SceneObject, ...]

    @classmethod
    def from_objects(cls, domain: Domain, objects: Sequence[SceneObject | Mapping[str, Any]],
                     *, where: str = "scene") -> Scene:
        if not isinstance(objects, Sequence) or isinstance(objects, str | bytes):
            raise DataError(f"{where}: 'objects' must be a list")
        if not objects:
            raise DataError(f"{where}: a scene needs at least one object")
        if len(objects) > MAX_SCENE_OBJECTS:
            raise DataError(f"{where}: {len(objects)} objects; at most {MAX_SCENE_OBJECTS}")
        parsed = tuple(o if isinstance(o, SceneObject) else
                       _object(o, domain, f"{where}: objects[{j}]")
                       for j, o in enumerate(objects))
        seen: set[str] = set()
        for o in parsed:
            if o.name in seen:
                raise DataError(f"{where}: two objects are named {o.name!r}")
            seen.add(o.name)
        return cls(domain=domain, objects=parsed)

    @classmethod
    def from_dict(cls, domain: Domain, data: Any, *, where: str = "scene") -> Scene:
        if not isinstance(data, Mapping) or "objects" not in data:
            raise DataError(f"{where}: a scene is a JSON object with an 'objects' list")
        extra = sorted(set(data) - {"objects", *_WATCH_SCENE_KEYS})
        if extra:
            raise DataError(f"{where}: unknown key {extra[0]!r}; valid: objects, "
                            f"{', '.join(_WATCH_SCENE_KEYS)}")
        return cls.from_objects(domain, data["objects"], where=where)

    @classmethod
    def read(cls, path: str | Path, domain: Domain) -> Scene:
        """Read a scene file (a regular file of at most MAX_SCENE_BYTES: a device or a FIFO
        is refused, never read); every problem is one DataError naming the file."""
        path = Path(path)
        raw = read_bounded(path, limit=MAX_SCENE_BYTES, what="scene file")
        data = load_json(raw, where=str(path))
        return cls.from_dict(domain, data, where=str(path))

    def to_dict(self) -> dict[str, Any]:
        return {"objects": [{"name": o.name, "kind": o.kind, "initial": o.initial,
                             "final": o.final} for o in self.objects]}

    def _indices(self, axis: str, attr: str) -> np.ndarray:
        return np.fromiter((self.domain.index(axis, getattr(o, attr)) for o in self.objects),
                           dtype=np.int64, count=len(self.objects))

    @property
    def kinds(self) -> np.ndarray:
        return self._indices("kind", "kind")

    @property
    def initial(self) -> np.ndarray:
        return self._indices("state", "initial")

    @property
    def final(self) -> np.ndarray:
        return self._indices("state", "final")

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(o.name for o in self.objects)
