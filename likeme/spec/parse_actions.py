"""A domain file's ``actions`` and ``[motions]``: names, skills, targets, parameters.

``actions`` as a list: an action named ``<skill>_<state>`` is that skill aimed at that
state, any other name has no skill (a names-only action). No ``[motions]``: one motion per
skill, named after it; the first skill (in action order) is the lifted one, the others slid.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from likeme.spec import values as v
from likeme.spec.actions import ActionSpec, MotionSpec

__all__ = ["parse_actions", "parse_motions", "unique"]


def unique(w: v.Where, key: str, names: list[str]) -> tuple[str, ...]:
    """``names`` as a tuple, or an error naming the first one listed twice."""
    seen: set[str] = set()
    for n in names:
        if n in seen:
            raise w.error(key, f"{n!r} is listed twice; every name must be unique")
        seen.add(n)
    return tuple(names)


def parse_actions(w: v.Where, raw: Any, states: tuple[str, ...]) -> dict[str, ActionSpec]:
    if raw is None:
        raise w.error("", "missing key 'actions'")
    if isinstance(raw, list):
        out = {}
        for a in unique(w, "actions", [v.text(w, "actions", a) for a in raw]):
            skill, target = _split(a, states)
            out[a] = ActionSpec(skill=skill, target=target)
        return out
    out = {}
    for a, spec in v.table(w, "actions", raw).items():
        key = f"actions.{a}"
        spec = v.table(w, key, spec)
        ranges = _ranges(w, key, spec.get("ranges", {}))
        v.keys(w, key, spec, ("skill", "target", "params", "ranges"),
               ("skill",) if ranges else ("skill", "target"))
        params = dict(v.table(w, f"{key}.params", spec.get("params", {})))
        for p, value in params.items():
            if not isinstance(value, bool | int | float | str):
                raise w.error(f"{key}.params.{p}", f"must be a number, boolean or string, "
                              f"got {value!r}")
        target = spec.get("target")
        out[a] = ActionSpec(skill=v.text(w, f"{key}.skill", spec["skill"]),
                            target=None if target is None else
                            v.name(w, f"{key}.target", target, states, "state"),
                            params=params, ranges=ranges)
    return out


def _ranges(w: v.Where, key: str, raw: Any) -> dict[str, tuple[float, float]]:
    """``[actions.NAME] ranges``: parameter -> [low, high], finite numbers, low < high."""
    out = {}
    for p, r in v.table(w, f"{key}.ranges", raw).items():
        ok = (isinstance(r, list) and len(r) == 2
              and all(isinstance(x, int | float) and not isinstance(x, bool) for x in r)
              and all(math.isfinite(x) for x in r) and r[0] < r[1])
        if not ok:
            raise w.error(f"{key}.ranges.{p}", f"must be [low, high] with finite low < high, "
                          f"got {r!r}")
        out[p] = (float(r[0]), float(r[1]))
    return out


def _split(action: str, states: tuple[str, ...]) -> tuple[str | None, str | None]:
    for s in sorted(states, key=len, reverse=True):
        skill = action.removesuffix("_" + s)
        if skill != action and skill:
            return skill, s
    return None, None


def parse_motions(w: v.Where, raw: Any, actions: Mapping[str, ActionSpec]) -> dict[str, MotionSpec]:
    if raw is None:   # one motion per skill; the first lifted, the others slid
        firsts = dict.fromkeys(a.skill for a in actions.values() if a.skill is not None)
        return {s: MotionSpec(lifted=j == 0, skill=s) for j, s in enumerate(firsts)}
    out = {}
    skills = tuple(dict.fromkeys(a.skill for a in actions.values() if a.skill is not None))
    for m, spec in v.table(w, "motions", raw).items():
        key = f"motions.{m}"
        spec = v.table(w, key, spec)
        v.keys(w, key, spec, ("lifted", "skill"), ("lifted",))
        skill = spec.get("skill")
        if skill is not None:
            v.name(w, f"{key}.skill", skill, skills, "skill")
        out[m] = MotionSpec(lifted=v.flag(w, f"{key}.lifted", spec["lifted"]), skill=skill)
    return out
