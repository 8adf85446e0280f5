"""A domain file's names -> the core Domain, with its motion -> final state -> action table.

The table each motion's skill implies (the motion's skill aimed at the final state) is the
default; ``[mimic.MOTION]`` entries ``final = "action"`` override only their pair.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from likeme.base.errors import DomainError
from likeme.core.domain import Domain
from likeme.spec import values as v
from likeme.spec.actions import ActionSpec, MotionSpec

__all__ = ["parse_names"]


def parse_names(w: v.Where, d: Mapping[str, Any], states: tuple[str, ...],
                actions: dict[str, ActionSpec], kinds: Mapping[str, Any],
                motions: Mapping[str, MotionSpec]) -> Domain:
    """The core Domain of the file's names, its mimic table merged from the skills' defaults
    and ``[mimic]``."""
    names = {"states": list(states), "actions": list(actions), "kinds": list(kinds)}
    for key in ("goals", "start_states"):
        if key in d:
            names[key] = d[key]
    plain = Domain.from_dict(names, where=w.source)
    derived = {m: {a.target: name for name, a in reversed(actions.items())
                   if a.skill == spec.skill and a.target is not None}
               for m, spec in motions.items() if spec.skill is not None}
    derived = {m: dict(sorted(t.items(), key=lambda kv: states.index(kv[0])))
               for m, t in derived.items() if t}
    given = _mimic(w, d.get("mimic", {}), tuple(derived) if derived else plain.motions)
    if not given and (not derived or _same_mimic(plain, derived)):
        return plain
    if not derived:   # a names-only file: the defaults are the actions named <motion>_<state>
        derived = {m: {s: plain.mimic(motion=m, final=s) for s in states
                       if f"{m}_{s}" in plain.actions} for m in plain.motions}
    merged = {m: {**derived.get(m, {}), **given.get(m, {})} for m in (*derived, *given)}
    merged = {m: dict(sorted(t.items(), key=lambda kv: states.index(kv[0])))
              for m, t in merged.items()}
    return Domain.from_dict({**names, "mimic": merged}, where=w.source)


def _mimic(w: v.Where, raw: Any, motions: tuple[str, ...]) -> dict[str, dict[str, str]]:
    """``[mimic.MOTION]`` tables as given (checked by Domain); a motion not in ``motions``
    (when there are any) names the valid ones."""
    out = {}
    for m, table in v.table(w, "mimic", raw).items():
        if motions:
            v.name(w, "mimic", m, motions, "motion")
        out[m] = dict(v.table(w, f"mimic.{m}", table))
    return out


def _same_mimic(plain: Domain, derived: Mapping[str, Mapping[str, str]]) -> bool:
    """Whether the names-only Domain already mimics exactly as ``derived`` says."""
    if tuple(derived) != plain.motions:
        return False
    for m, table in derived.items():
        for s in plain.states:
            try:
                got = plain.mimic(motion=m, final=s)
            except DomainError:
                got = None
            if got != table.get(s):
                return False
    return True
