"""A domain file (TOML) or dict -> DomainSpec, with every value checked at the boundary.

Top-level keys: ``states``, ``actions``, ``kinds``, ``goals``, ``start_states``, ``mimic``
(today's names-only format), ``description``, ``[table]``, ``[regions.STATE]``,
``[actions.NAME]``, ``[kinds.NAME]``, ``[motions.NAME]``, ``[costs]``, ``horizon``,
``[rules.NAME]``, ``[scene]`` (``lay_with``: the actions the simulator lays objects with,
see ``likeme.world.tabletop``), ``[robot]`` (``arm``: the simulator's arm, see
``likeme.world.arms``; the simulator checks the name). Rules for files that leave things
out (documented in the README):

- no ``[table]``: the paper's round table (``load_domain(None)``'s);
- no ``[regions]``: a file with as many states as the paper's gets the paper's regions
  *by position* (its i-th state the paper's i-th region); otherwise it has no geometry
  (fine for learning and inference; perception and the simulator refuse it);
- ``actions`` as a list: an action named ``<skill>_<state>`` is that skill aimed at that
  state, any other name has no skill (a names-only action);
- ``kinds`` as a list: the built-in kinds by name, other names undefined;
- no ``[motions]``: one motion per skill, named after it; the first skill (in action
  order) is the lifted one, the others slid;
- ``[mimic.MOTION]``: each entry ``final = "action"`` overrides only that pair; every other
  motion and final state keeps its default (the motion's skill aimed at the final state).

Every list of names is checked for duplicates, every name a key refers to against the
names it may be (the message lists them).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

from likeme.base.errors import DomainError
from likeme.base.files import load_toml, read_toml
from likeme.core.domain import MAX_DOMAIN_BYTES, Domain
from likeme.core.planning.costs import COST_KEYS
from likeme.core.tidying.rules import RuleSet
from likeme.spec import values as v
from likeme.spec.actions import ActionSpec, MotionSpec
from likeme.spec.builtin import BUILTIN_KINDS
from likeme.spec.check import check_regions
from likeme.spec.domain_spec import DomainSpec
from likeme.spec.parse_geometry import check_centre, parse_region, parse_table
from likeme.spec.parse_kinds import parse_kind

__all__ = ["load_domain", "parse_domain", "PAPER", "MAX_DOMAIN_BYTES"]

PAPER = "paper"                  # the source name of the shipped default domain
_KEYS = ("description", "states", "actions", "kinds", "goals", "start_states", "mimic",
         "table", "regions", "motions", "costs", "horizon", "rules", "scene", "robot")


def load_domain(path: str | Path | None) -> DomainSpec:
    """The domain file at ``path``; None: the shipped paper domain."""
    if path is None:
        return _paper()
    path = Path(path)
    data = read_toml(path, limit=MAX_DOMAIN_BYTES, error=DomainError, what="domain file")
    return parse_domain(data, where=str(path), folder=path.parent)


@lru_cache(maxsize=1)
def _paper() -> DomainSpec:
    """The shipped paper domain, parsed once: a packaged file that cannot change while the
    process runs, read into a frozen DomainSpec (the one module-level memo of the package,
    holding a constant; ``_paper.cache_clear()`` drops it)."""
    text = resources.files("likeme").joinpath("data/domains/paper.toml").read_text("utf-8")
    return parse_domain(load_toml(text, where=PAPER, error=DomainError), where=PAPER)


def parse_domain(data: Any, *, where: str = "domain", folder: Path | None = None) -> DomainSpec:
    """Build a DomainSpec from a parsed TOML/JSON dict; errors name ``where``."""
    w = v.Where(where)
    d = v.table(w, "", data)
    v.keys(w, "", d, _KEYS, ("states",) if "regions" not in d else ())
    states = _states(w, d)
    actions = _actions(w, d.get("actions"), states)
    kinds = _kinds(w, d.get("kinds"), folder)
    table, regions = _geometry(w, d, states)
    if "regions" in d and all(a.target is not None for a in actions.values()):
        aimed = {a.target for a in actions.values()}
        for s in states:
            if s not in aimed:
                raise w.error(f"regions.{s}", "is unreachable: no action targets it "
                              f"(targets: {', '.join(t for t in states if t in aimed)})")
    motions = _motions(w, d.get("motions"), actions)
    domain = _domain(w, d, states, actions, kinds, motions)
    return DomainSpec(domain=domain, table=table, regions=regions, actions=actions,
                      kinds={k: s for k, s in kinds.items() if s is not None}, motions=motions,
                      costs=_costs(w, domain, d.get("costs", {})),
                      rules=_rules(w, domain, d.get("rules", {})),
                      horizon=_horizon(w, d.get("horizon")),
                      lay_with=_lay_with(w, d.get("scene", {}), actions),
                      arm=_arm(w, d.get("robot", {})),
                      description=_description(w, d.get("description", "")),
                      source=where)


def _states(w: v.Where, d: Mapping[str, Any]) -> tuple[str, ...]:
    if "states" in d:
        states = d["states"]
        if not isinstance(states, list) or not states:
            raise w.error("states", f"must be a non-empty list of names, got {states!r}")
        return _unique(w, "states", [v.text(w, "states", s) for s in states])
    return tuple(v.table(w, "regions", d["regions"]))


def _unique(w: v.Where, key: str, names: list[str]) -> tuple[str, ...]:
    """``names`` as a tuple, or an error naming the first one listed twice."""
    seen: set[str] = set()
    for n in names:
        if n in seen:
            raise w.error(key, f"{n!r} is listed twice; every name must be unique")
        seen.add(n)
    return tuple(names)


def _actions(w: v.Where, raw: Any, states: tuple[str, ...]) -> dict[str, ActionSpec]:
    if raw is None:
        raise w.error("", "missing key 'actions'")
    if isinstance(raw, list):
        out = {}
        for a in _unique(w, "actions", [v.text(w, "actions", a) for a in raw]):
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


def _kinds(w: v.Where, raw: Any, folder: Path | None) -> dict[str, Any]:
    if raw is None:
        raise w.error("", "missing key 'kinds'")
    if isinstance(raw, list):
        names = _unique(w, "kinds", [v.text(w, "kinds", k) for k in raw])
        return {k: BUILTIN_KINDS.get(k) for k in names}
    return {k: parse_kind(w, k, spec, folder) for k, spec in v.table(w, "kinds", raw).items()}


def _geometry(w: v.Where, d: Mapping[str, Any], states: tuple[str, ...]):
    if "regions" not in d:
        if "table" in d:
            raise w.error("table", "a [table] needs [regions.STATE] for every state")
        if len(states) != len(_paper_states()):
            return None, {}
        paper = _paper()
        return paper.table, dict(zip(states, paper.regions.values(), strict=True))
    table = parse_table(w, d["table"]) if "table" in d else _paper().geometry
    raw = v.table(w, "regions", d["regions"])
    for s in raw:
        if s not in states:
            raise w.error(f"regions.{s}", f"is not a state; valid: {', '.join(states)}")
    for s in states:
        if s not in raw:
            raise w.error("regions", f"missing [regions.{s}]: every state needs a region")
    regions = {s: parse_region(w, s, raw[s], table) for s in states}
    check_regions(w, states, list(regions.values()), table)
    for s in states:
        if "centre" in raw[s]:
            check_centre(w, s, regions[s])
    return table, regions


def _description(w: v.Where, raw: Any) -> str:
    """The file's one-line description: a string (a table or a number is refused)."""
    if not isinstance(raw, str):
        raise w.error("description", f"must be a string, got {raw!r}")
    return raw


def _paper_states() -> tuple[str, ...]:
    return _paper().domain.states


def _motions(w: v.Where, raw: Any, actions: Mapping[str, ActionSpec]) -> dict[str, MotionSpec]:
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


def _domain(w: v.Where, d: Mapping[str, Any], states, actions, kinds, motions) -> Domain:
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


def _rules(w: v.Where, domain: Domain, raw: Any) -> dict[str, Any]:
    """The ``[rules]`` table, checked by the one rule parser (likeme.core.tidying.rules)."""
    rules = v.table(w, "rules", raw)
    RuleSet.from_dict(domain, rules, where=w.source)
    return {k: dict(r) if isinstance(r, Mapping) else r for k, r in rules.items()}


def _costs(w: v.Where, domain: Domain, raw: Any) -> dict[str, Any]:
    """The ``[costs]`` table: its keys and ``act``'s action names checked here (the values
    together, with any command-line flags over them, by likeme.core.costs when used)."""
    costs = dict(v.table(w, "costs", raw))
    v.keys(w, "costs", costs, COST_KEYS)
    act = costs.get("act")
    if isinstance(act, Mapping):
        for a in act:
            v.name(w, "costs.act", a, domain.actions, "action")
    return costs


def _horizon(w: v.Where, raw: Any) -> int | None:
    if raw is None:
        return None
    if isinstance(raw, bool) or not isinstance(raw, int) or raw < 1:
        raise w.error("horizon", f"must be a whole number >= 1, got {raw!r}")
    return raw


def _lay_with(w: v.Where, raw: Any, actions: Mapping[str, ActionSpec]) -> tuple[str, ...]:
    """``[scene] lay_with``: names of actions with a skill and a target (default none)."""
    scene = v.table(w, "scene", raw)
    v.keys(w, "scene", scene, ("lay_with",))
    names = scene.get("lay_with", [])
    if not isinstance(names, list):
        raise w.error("scene.lay_with", f"must be a list of action names, got {names!r}")
    aimed = [a for a, spec in actions.items() if spec.skill is not None]
    return tuple(v.name(w, "scene.lay_with", a, aimed, "action with a skill") for a in names)


def _arm(w: v.Where, raw: Any) -> str | None:
    """``[robot] arm``: the simulator's arm by name (default: none said, the simulator's)."""
    robot = v.table(w, "robot", raw)
    v.keys(w, "robot", robot, ("arm",))
    return None if "arm" not in robot else v.text(w, "robot.arm", robot["arm"])
