"""Arrangement rules: what a tidy table looks like, for every object on it.

A rule maps each object kind to the state an object of that kind must end in, or to
nothing (the rule does not cover that kind: any state satisfies it). A domain file
declares rules as tables ``[rules.NAME]``:

- ``target = STATE`` with optional ``kinds = [KIND, ...]`` (the kinds it covers; all if
  omitted): "every object of kinds K ends in S";
- ``map = {KIND = STATE, ...}``: sort by kind;
- optional ``prior = w`` (a positive weight; the prior over rules is the normalised
  weights, uniform by default).

Scalar keys of ``[rules]`` set the inference parameters (see :class:`RuleSet`):
``threshold`` (ask "did you mean ...?" when the MAP rule's posterior is below it),
``p_act`` and ``p_stray``. A domain without rules gets one rule per goal, "every object
ends in the goal's target state", so that one-object demonstrations give exactly the
paper's goal inference.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from likeme.base.errors import DomainError, UnknownNameError
from likeme.base.limits import MAX_PRIOR, MAX_RULES, check_size
from likeme.core.domain import Domain

__all__ = ["RuleSet", "UNCOVERED", "DEFAULT_THRESHOLD", "DEFAULT_P_ACT", "DEFAULT_P_STRAY"]

#: Target of a kind a rule does not cover.
UNCOVERED = -1
#: Below this posterior the MAP rule is not decisive and the robot asks "did you mean ...?".
DEFAULT_THRESHOLD = 0.8
#: Probability that a person who follows a rule acts on a given object the rule covers
#: during one demonstration (a partial demonstration leaves the rest to the robot):
#: 0.5 makes an untouched violating object weak evidence (a factor of about 2) against.
DEFAULT_P_ACT = 0.5
#: Probability that a person moves an object the rule does not cover (a stray move).
DEFAULT_P_STRAY = 0.02
_SETTINGS = ("threshold", "p_act", "p_stray")
_RULE_KEYS = ("target", "kinds", "map", "prior")


def _probability(value: Any, key: str, where: str, *, open_low: bool) -> float:
    ok = isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)
    low_ok = ok and (value > 0 if open_low else value >= 0)
    if not (low_ok and value <= 1):
        bound = "(0, 1]" if open_low else "[0, 1]"
        raise DomainError(f"{where}: rules.{key} must be a number in {bound}, got {value!r}")
    return float(value)


def _state(domain: Domain, state: Any, where: str) -> int:
    if not isinstance(state, str):
        raise DomainError(f"{where}: a state must be a name, got {state!r}")
    return domain.index("state", state, where=where)


def _targets(domain: Domain, name: str, table: Any, where: str) -> tuple[int, ...]:
    here = f"{where}: rules.{name}"
    if not isinstance(table, Mapping):
        raise DomainError(f"{here} must be a table with 'target' or 'map'")
    unknown = sorted(set(table) - set(_RULE_KEYS))
    if unknown:
        raise DomainError(f"{here}: unknown key {unknown[0]!r}; valid: {', '.join(_RULE_KEYS)}")
    if ("target" in table) == ("map" in table):
        raise DomainError(f"{here} needs exactly one of 'target' or 'map'")
    targets = [UNCOVERED] * len(domain.kinds)
    if "map" in table:
        if "kinds" in table:
            raise DomainError(f"{here}: 'kinds' goes with 'target', not with 'map'")
        mapping = table["map"]
        if not isinstance(mapping, Mapping) or not mapping:
            raise DomainError(f"{here}.map must map at least one kind to a state")
        for kind, state in mapping.items():
            targets[domain.index("kind", kind, where=f"{here}.map")] = _state(
                domain, state, f"{here}.map.{kind}")
        return tuple(targets)
    state = _state(domain, table["target"], f"{here}.target")
    kinds = table.get("kinds", list(domain.kinds))
    if not isinstance(kinds, list) or not kinds:
        raise DomainError(f"{here}.kinds must be a non-empty list of kinds "
                          f"(an empty one covers nothing and no arrangement tests it)")
    for kind in kinds:
        targets[domain.index("kind", kind, where=f"{here}.kinds")] = state
    return tuple(targets)


@dataclass(frozen=True)
class RuleSet:
    """A finite set of arrangement rules over a domain.

    names       rule names, in file order (ties go to the earlier one)
    targets     (n_rules, n_kinds) int: target state of each kind, ``UNCOVERED`` (-1) if none
    prior       (n_rules,) float, sums to 1
    threshold   MAP posterior below which the robot asks which rule was meant
    p_act       P(the person acts on a covered object during the demonstration)
    p_stray     P(the person moves an object the rule does not cover)
    """

    domain: Domain
    names: tuple[str, ...]
    targets: np.ndarray
    prior: np.ndarray
    threshold: float = DEFAULT_THRESHOLD
    p_act: float = DEFAULT_P_ACT
    p_stray: float = DEFAULT_P_STRAY

    @classmethod
    def from_goals(cls, domain: Domain) -> RuleSet:
        """One rule per goal: every object ends in the goal's target state."""
        targets = np.repeat(np.asarray(domain.targets(), dtype=np.int64)[:, None],
                            len(domain.kinds), axis=1)
        n = len(domain.goal_names)
        return cls._frozen(domain, domain.goal_names, targets, np.full(n, 1.0 / n), {})

    @classmethod
    def from_dict(cls, domain: Domain, raw: Mapping[str, Any] | None, *,
                  where: str = "domain") -> RuleSet:
        """Rules from a domain file's ``[rules]`` table; ``None`` or no rule tables gives
        :meth:`from_goals` (with the table's settings)."""
        raw = dict(raw or {})
        settings = {k: raw.pop(k) for k in _SETTINGS if k in raw}
        for k, v in raw.items():
            if not isinstance(v, Mapping):
                raise DomainError(f"{where}: rules.{k} is neither a rule table nor one of "
                                  f"the settings {', '.join(_SETTINGS)}")
        check_size(len(raw), limit=MAX_RULES, what="rules", where=f"{where}: rules",
                   error=DomainError)
        if not raw:
            base = cls.from_goals(domain)
            return cls._frozen(domain, base.names, base.targets, base.prior, settings, where)
        try:
            rows = [_targets(domain, name, table, where) for name, table in raw.items()]
        except UnknownNameError as exc:
            raise DomainError(str(exc)) from None
        weights = [raw[name].get("prior", 1.0) for name in raw]
        for name, w in zip(raw, weights, strict=True):
            if not (isinstance(w, int | float) and not isinstance(w, bool)
                    and math.isfinite(w) and 0 < w <= MAX_PRIOR):
                raise DomainError(f"{where}: rules.{name}.prior must be a positive number "
                                  f"up to {MAX_PRIOR:.0f}, got {w!r}")
        prior = np.asarray(weights, dtype=float)
        return cls._frozen(domain, tuple(raw), np.asarray(rows, dtype=np.int64),
                           prior / prior.sum(), settings, where)

    @classmethod
    def _frozen(cls, domain: Domain, names: tuple[str, ...], targets: np.ndarray,
                prior: np.ndarray, settings: Mapping[str, Any], where: str = "domain") -> RuleSet:
        values = {k: _probability(settings[k], k, where, open_low=k == "p_act")
                  for k in _SETTINGS if k in settings}
        targets.setflags(write=False)
        prior.setflags(write=False)
        return cls(domain=domain, names=tuple(names), targets=targets, prior=prior, **values)

    def index(self, name: str) -> int:
        """Position of rule ``name``; UnknownNameError listing the rules otherwise."""
        try:
            return self.names.index(name)
        except ValueError:
            raise UnknownNameError("rule", name, self.names) from None

    def target_of(self, rule: str, kind: str) -> str | None:
        """The state an object of ``kind`` must end in under ``rule`` (None: uncovered)."""
        t = int(self.targets[self.index(rule), self.domain.index("kind", kind)])
        return None if t == UNCOVERED else self.domain.states[t]

    def __len__(self) -> int:
        return len(self.names)
