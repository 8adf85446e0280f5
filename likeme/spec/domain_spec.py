"""DomainSpec: everything a domain file says, and THE classifier of table positions.

Perception's state of a detection and the simulator's ground truth both call
``state_of``/``state_index``, so the two cannot disagree by construction.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from likeme.base.errors import DomainError
from likeme.core.domain import Domain
from likeme.spec.actions import ActionSpec, MotionSpec
from likeme.spec.kinds import KindSpec
from likeme.spec.regions import Region
from likeme.spec.shapes import SIGN_REACH
from likeme.spec.table import Table

__all__ = ["DomainSpec"]


@dataclass(frozen=True, eq=False)
class DomainSpec:
    """A parsed domain file (``likeme.spec.load_domain``).

    domain: the names (states, actions, kinds, goals, start_states, mimic).  table: the
    outline (None: a names-only domain).  regions: state -> Region, in state order.
    actions: action -> ActionSpec.  kinds: kind -> KindSpec (kinds a names-only file
    does not define are absent).  motions: demonstration motion -> MotionSpec.  costs,
    rules: raw tables (validated by the planner and rule code).  horizon: steps or None.
    lay_with: actions the simulator lays a fresh scene's objects with (``[scene]``; empty:
    spawned where each region's ``spawn`` says).  arm: the simulator's arm (``[robot]``;
    None: the simulator's default).
    source: the file path, or "paper" for the shipped default.
    """

    domain: Domain
    table: Table | None
    regions: Mapping[str, Region]
    actions: Mapping[str, ActionSpec]
    kinds: Mapping[str, KindSpec]
    motions: Mapping[str, MotionSpec]
    costs: Mapping[str, Any] = field(default_factory=dict)
    rules: Mapping[str, Any] = field(default_factory=dict)
    horizon: int | None = None
    lay_with: tuple[str, ...] = ()
    arm: str | None = None
    description: str = ""
    source: str = "domain"

    # ------------------------------------------------------------------ geometry
    @property
    def has_geometry(self) -> bool:
        return bool(self.regions)

    def _need_geometry(self) -> None:
        if not self.regions:
            raise DomainError(f"{self.source}: the domain declares no [regions]; perception "
                              "and the simulator need a region for every state")

    def state_index(self, xy) -> np.ndarray:
        """State index (domain order) of each point, (..., 2) [m] -> (...) int. On a
        boundary shared by two regions the earlier state wins."""
        self._need_geometry()
        p = np.asarray(xy, dtype=float)
        edges: dict[int, np.ndarray] = {}   # each table's edge depth once (all regions
        inside = []                         # share the domain's table)
        for r in self.regions.values():
            if id(r.table) not in edges:
                edges[id(r.table)] = np.asarray(r.table.outline.depth(p, reach=SIGN_REACH))
            inside.append(r.depth(p, edges[id(r.table)], reach=SIGN_REACH) >= 0.0)
        return np.argmax(np.stack(inside), axis=0)

    def state_of(self, xy) -> str:
        """THE classifier: the state of table-frame point ``xy`` (2,) [m]."""
        return self.domain.states[int(self.state_index(np.asarray(xy, dtype=float)[:2]))]

    @property
    def geometry(self) -> Table:
        """The table of a domain with geometry; DomainError for a names-only domain (its
        states have no regions, so nothing can be placed, rendered or read on it)."""
        if self.table is None:
            raise DomainError(f"{self.source}: the domain has no table geometry (no [regions]); "
                              "its states are names only")
        return self.table

    @property
    def outside_state(self) -> str | None:
        """The state beyond the table's edge (the first outside region's), if any."""
        return next((s for s, r in self.regions.items() if not r.on_table), None)

    def motion(self, *, lifted: bool) -> str | None:
        """The first demonstration motion that is (not) lifted, or None."""
        return next((m for m, s in self.motions.items() if s.lifted == lifted), None)

    # ------------------------------------------------------------------ serialisation
    def to_dict(self) -> dict[str, Any]:
        """The canonical JSON/TOML-able dict; ``DomainSpec.from_dict(s.to_dict()) == s``."""
        dom = self.domain
        d: dict[str, Any] = {"states": list(dom.states)}
        if all(a.skill is not None for a in self.actions.values()):
            d["actions"] = {n: a.to_dict() for n, a in self.actions.items()}
        else:
            d["actions"] = list(self.actions)
        if set(self.kinds) == set(dom.kinds):
            d["kinds"] = {k: self.kinds[k].to_dict() for k in dom.kinds}
        else:
            d["kinds"] = list(dom.kinds)
        d.update(goals=dict(dom.goals), start_states=list(dom.start_states))
        if dom.mimic_table:
            d["mimic"] = {m: dict(t) for m, t in dom.mimic_table.items()}
        if self.regions:
            d["table"] = self.geometry.to_dict()
            d["regions"] = {s: r.to_dict() for s, r in self.regions.items()}
        d["motions"] = {m: s.to_dict() for m, s in self.motions.items()}
        for key in ("costs", "rules"):
            if getattr(self, key):
                d[key] = json.loads(json.dumps(getattr(self, key)))
        if self.horizon is not None:
            d["horizon"] = self.horizon
        if self.lay_with:
            d["scene"] = {"lay_with": list(self.lay_with)}
        if self.arm is not None:
            d["robot"] = {"arm": self.arm}
        if self.description:
            d["description"] = self.description
        return d

    def with_arm(self, arm: str | None) -> DomainSpec:
        """This domain with the simulator's arm ``arm`` (None: the simulator's default)."""
        return replace(self, arm=arm)

    @classmethod
    def from_dict(cls, d: Any, *, where: str = "domain") -> DomainSpec:
        """Rebuild from ``to_dict()`` (or any domain dict); errors name ``where``."""
        from likeme.spec.load import parse_domain

        return parse_domain(d, where=where, folder=None)

    @property
    def digest(self) -> str:
        """A stable sha256 of the canonical dict (not of the source's name)."""
        text = json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode("utf-8")).hexdigest()

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, DomainSpec):
            return NotImplemented
        return self.to_dict() == other.to_dict()

    def __hash__(self) -> int:
        return hash(self.digest)

    def __repr__(self) -> str:
        return (f"DomainSpec(source={self.source!r}, states={self.domain.states}, "
                f"actions={self.domain.actions}, kinds={self.domain.kinds})")

    @property
    def folder(self) -> Path | None:
        """The domain file's folder (None for the shipped default or a dict)."""
        p = Path(self.source)
        return p.parent if p.suffix == ".toml" else None
