"""Domain: the named finite sets the model reasons over.

States, actions and object kinds are tuples whose order is the *domain order*: it fixes
array axes and breaks ties (the earlier name wins). A goal is a name with a target state
("the object ends in that state"); by default there is one goal per state, named after it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any

from likeme.base.errors import DomainError, UnknownNameError
from likeme.base.files import load_toml, read_toml
from likeme.base.limits import (
    MAX_ACTIONS,
    MAX_GOALS,
    MAX_KINDS,
    MAX_STATES,
    MAX_TABLE_CELLS,
    check_name,
    check_size,
    duplicates,
)

__all__ = ["Domain", "MAX_DOMAIN_BYTES"]

#: Largest domain file read [bytes], checked before reading; a real one is ~1 KB.
MAX_DOMAIN_BYTES = 1 << 20

_AXES = ("state", "action", "kind", "goal")
#: The shipped paper domain (inside the ``likeme`` package), whose names default() reads.
PAPER_FILE = "data/domains/paper.toml"
#: Keys of a domain file that only ``likeme.spec.load_domain`` reads (geometry, rules...).
_FULL_KEYS = ("description", "table", "regions", "motions", "costs", "horizon", "rules", "scene")
#: The most names of each list of a domain (see likeme.base.limits).
_MOST = {"states": MAX_STATES, "actions": MAX_ACTIONS, "kinds": MAX_KINDS,
         "start_states": MAX_STATES}


def _names(value: Any, what: str, where: str, *, required: bool = True) -> tuple[str, ...]:
    if not isinstance(value, Sequence) or isinstance(value, str):
        raise DomainError(f"{where}: {what} must be a list of names, got {value!r}")
    names = tuple(value)
    if required and not names:
        raise DomainError(f"{where}: {what} must not be empty")
    check_size(len(names), limit=_MOST.get(what, MAX_STATES), what=what, where=where,
               error=DomainError)
    for n in names:
        if not isinstance(n, str) or not n:
            raise DomainError(f"{where}: every name in {what} must be a non-empty string, "
                              f"got {n!r}")
        check_name(n, what=what, where=where, error=DomainError)
    dup = duplicates(names)
    if dup:
        raise DomainError(f"{where}: duplicate name in {what}: {', '.join(dup)}")
    return names


@dataclass(frozen=True)
class Domain:
    """Named finite states, actions, goals and object kinds.

    ``goals`` maps goal name -> target state (ordered); ``start_states`` are where
    demonstrations start; ``mimic_table`` maps motion -> {final state -> action} for the
    trajectory baseline (empty: the action named ``<motion>_<final>``).
    """

    states: tuple[str, ...]
    actions: tuple[str, ...]
    kinds: tuple[str, ...]
    goals: Mapping[str, str] = field(default_factory=dict)
    start_states: tuple[str, ...] = ()
    mimic_table: Mapping[str, Mapping[str, str]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        where = "domain"
        object.__setattr__(self, "states", _names(self.states, "states", where))
        object.__setattr__(self, "actions", _names(self.actions, "actions", where))
        object.__setattr__(self, "kinds", _names(self.kinds, "kinds", where))
        cells = len(self.kinds) * len(self.states) ** 2 * len(self.actions)
        check_size(cells, limit=MAX_TABLE_CELLS, error=DomainError, where=where,
                   what="transition-table cells (kinds x states x actions x states)")
        lookup = {axis: {n: j for j, n in enumerate(getattr(self, axis + "s"))}
                  for axis in ("state", "action", "kind")}
        object.__setattr__(self, "_lookup", lookup)
        goals = dict(self.goals) if self.goals else {s: s for s in self.states}
        check_size(len(goals), limit=MAX_GOALS, what="goals", where=where, error=DomainError)
        for g, s in goals.items():
            if not isinstance(g, str) or not g:
                raise DomainError(f"{where}: goal names must be non-empty strings, got {g!r}")
            check_name(g, what="goals", where=where, error=DomainError)
            if s not in self.states:
                raise UnknownNameError("state", s, self.states, where=f"{where}: goal {g!r}")
        object.__setattr__(self, "goals", goals)
        object.__setattr__(self, "_goal_names", tuple(goals))
        lookup["goal"] = {g: j for j, g in enumerate(goals)}
        starts = _names(self.start_states, "start_states", where, required=False)
        for s in starts:
            self.index("state", s)
        object.__setattr__(self, "start_states", starts or self.states)
        mimic = {}
        for motion, table in dict(self.mimic_table).items():
            if not isinstance(table, Mapping):
                raise DomainError(f"{where}: mimic.{motion} must map final state -> action")
            for s, a in table.items():
                self.index("state", s)
                self.index("action", a)
            mimic[str(motion)] = dict(table)
        object.__setattr__(self, "mimic_table", mimic)

    def __hash__(self) -> int:  # the mapping fields are dicts; hash their items
        return hash((self.states, self.actions, self.kinds, tuple(self.goals.items()),
                     self.start_states, tuple((m, tuple(t.items()))
                                              for m, t in self.mimic_table.items())))

    # ------------------------------------------------------------------ construction
    @classmethod
    def default(cls) -> Domain:
        """The paper's domain: three regions, six actions, three toy objects.

        The shipped ``likeme/data/domains/paper.toml`` read at the level of names (its
        ``states``, ``start_states``, ``goals`` and the keys of its ``[actions]`` and
        ``[kinds]`` tables) by :meth:`from_dict`, as ``likeme.spec.load_domain`` reads
        them; the rest of that file (geometry, skills, motions) is the spec's, and
        ``tests/spec/test_load.py`` checks that its motions imply no other mimic table.
        No code tests these names."""
        return cls.from_dict(_paper_names(), where=PAPER_FILE)

    @classmethod
    def from_dict(cls, d: Any, *, where: str = "domain") -> Domain:
        """Build from a dict with ``states``, ``actions``, ``kinds`` and optional ``goals``,
        ``start_states``, ``mimic``; errors name ``where``."""
        if not isinstance(d, Mapping):
            raise DomainError(f"{where}: a domain must be a table/object, got {type(d).__name__}")
        unknown = sorted(set(d) - {"states", "actions", "kinds", "goals", "start_states", "mimic"})
        full = [k for k in unknown if k in _FULL_KEYS]
        if full:
            raise DomainError(f"{where}: {full[0]!r} belongs to a full domain file; read it with "
                              "likeme.spec.load_domain(path) (its .domain is this Domain; every "
                              "likeme command does so)")
        if unknown:
            raise DomainError(f"{where}: unknown domain key {unknown[0]!r}; valid: states, "
                              "actions, kinds, goals, start_states, mimic")
        for key in ("states", "actions", "kinds"):
            if key not in d:
                raise DomainError(f"{where}: missing key {key!r}")
        goals = d.get("goals", {})
        mimic = d.get("mimic", {})
        if not isinstance(goals, Mapping) or not isinstance(mimic, Mapping):
            raise DomainError(f"{where}: 'goals' and 'mimic' must be tables")
        try:
            return cls(states=_names(d["states"], "states", where),
                       actions=_names(d["actions"], "actions", where),
                       kinds=_names(d["kinds"], "kinds", where),
                       goals=goals, start_states=d.get("start_states", ()), mimic_table=mimic)
        except UnknownNameError as exc:
            raise UnknownNameError(exc.what, exc.name, exc.valid, where=where) from None
        except DomainError as exc:  # the name checks name ``where`` already
            msg = str(exc).removeprefix("domain: ").removeprefix(f"{where}: ")
            raise DomainError(f"{where}: {msg}") from None

    @classmethod
    def from_toml(cls, path: str | Path) -> Domain:
        """Read a domain TOML file (see :meth:`from_dict` for the keys)."""
        data = read_toml(path, limit=MAX_DOMAIN_BYTES, error=DomainError, what="domain file")
        return cls.from_dict(data, where=str(path))

    def to_dict(self) -> dict[str, Any]:
        """JSON/TOML-able form; ``Domain.from_dict(d.to_dict()) == d``."""
        d: dict[str, Any] = {"states": list(self.states), "actions": list(self.actions),
                             "kinds": list(self.kinds), "goals": dict(self.goals),
                             "start_states": list(self.start_states)}
        if self.mimic_table:
            d["mimic"] = {m: dict(t) for m, t in self.mimic_table.items()}
        return d

    # ------------------------------------------------------------------ queries
    @property
    def goal_names(self) -> tuple[str, ...]:
        return self._goal_names  # type: ignore[attr-defined]

    @property
    def motions(self) -> tuple[str, ...]:
        """Demonstration motions: the ``[mimic]`` table's, else every ``m`` with an action
        ``m_<state>`` (in action order)."""
        if self.mimic_table:
            return tuple(self.mimic_table)
        found: list[str] = []
        for a in self.actions:
            for s in self.states:
                m = a.removesuffix("_" + s)
                if m != a and m and m not in found:
                    found.append(m)
        return tuple(found)

    def mimic(self, *, motion: str, final: str) -> str:
        """The trajectory baseline's action: repeat ``motion`` toward ``final``."""
        self.index("state", final)
        if motion not in self.motions:
            raise UnknownNameError("motion", motion, self.motions)
        if self.mimic_table:
            action = self.mimic_table[motion].get(final)
        else:
            action = f"{motion}_{final}"
        if action is None or action not in self.actions:
            raise DomainError(f"domain: no action mimics motion {motion!r} toward {final!r}")
        return action

    def names(self, axis: str) -> tuple[str, ...]:
        """The names along ``axis``: "state", "action", "kind" or "goal"."""
        if axis == "goal":
            return self.goal_names
        if axis not in _AXES:
            raise UnknownNameError("axis", axis, _AXES)
        return getattr(self, axis + "s")

    def first_difference(self, other: Domain, axes: tuple[str, ...]
                         ) -> tuple[str, int, str, str] | None:
        """The first name along ``axes`` (in that order, then domain order) where ``other``
        differs: ``(axis, position from 1, this name, other's name)``, each name as its
        repr or ``missing``; None when they agree."""
        for axis in axes:
            mine, theirs = self.names(axis), other.names(axis)
            for j in range(max(len(mine), len(theirs))):
                x = mine[j] if j < len(mine) else None
                y = theirs[j] if j < len(theirs) else None
                if x != y:
                    told = tuple(repr(n) if n is not None else "missing" for n in (x, y))
                    return axis, j + 1, told[0], told[1]
        return None

    def index(self, axis: str, name: str, *, where: str = "") -> int:
        """Position of ``name`` along ``axis``; raises UnknownNameError listing valid names."""
        try:
            return self._lookup[axis][name]  # type: ignore[attr-defined]
        except (KeyError, TypeError):
            raise UnknownNameError(axis, name, self.names(axis), where=where) from None

    def targets(self) -> tuple[int, ...]:
        """Target state index of each goal, in goal order."""
        return tuple(self.states.index(s) for s in self.goals.values())

    @property
    def shape(self) -> tuple[int, int, int, int]:
        """Shape of a counts array: ``(n_kinds, n_states, n_actions, n_states)``."""
        return (len(self.kinds), len(self.states), len(self.actions), len(self.states))


@lru_cache(maxsize=1)
def _paper_names() -> Mapping[str, Any]:
    """The name-level keys of the shipped paper domain, read once (a constant file of the
    installed package): ``states``, ``start_states`` and ``goals`` as the file gives them,
    ``actions`` and ``kinds`` as the names of its tables."""
    text = resources.files("likeme").joinpath(PAPER_FILE).read_text("utf-8")
    d = load_toml(text, where=PAPER_FILE, error=DomainError)
    names: dict[str, Any] = {k: d[k] for k in ("states", "start_states", "goals") if k in d}
    names.update({k: tuple(d[k]) for k in ("actions", "kinds")})
    return MappingProxyType(names)
