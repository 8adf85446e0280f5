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

from collections.abc import Mapping
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

from likeme.base.errors import DomainError
from likeme.base.files import load_toml, read_toml
from likeme.core.domain import MAX_DOMAIN_BYTES
from likeme.spec import values as v
from likeme.spec.builtin import BUILTIN_KINDS
from likeme.spec.check import check_regions
from likeme.spec.domain_spec import DomainSpec
from likeme.spec.parse_actions import parse_actions, parse_motions, unique
from likeme.spec.parse_geometry import check_centre, parse_region, parse_table
from likeme.spec.parse_kinds import parse_kind
from likeme.spec.parse_names import parse_names
from likeme.spec.parse_sections import (
    parse_arm,
    parse_costs,
    parse_description,
    parse_horizon,
    parse_lay_with,
    parse_rules,
)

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
    actions = parse_actions(w, d.get("actions"), states)
    kinds = _kinds(w, d.get("kinds"), folder)
    table, regions = _geometry(w, d, states)
    if "regions" in d and all(a.target is not None for a in actions.values()):
        aimed = {a.target for a in actions.values()}
        for s in states:
            if s not in aimed:
                raise w.error(f"regions.{s}", "is unreachable: no action targets it "
                              f"(targets: {', '.join(t for t in states if t in aimed)})")
    motions = parse_motions(w, d.get("motions"), actions)
    domain = parse_names(w, d, states, actions, kinds, motions)
    return DomainSpec(domain=domain, table=table, regions=regions, actions=actions,
                      kinds={k: s for k, s in kinds.items() if s is not None}, motions=motions,
                      costs=parse_costs(w, domain, d.get("costs", {})),
                      rules=parse_rules(w, domain, d.get("rules", {})),
                      horizon=parse_horizon(w, d.get("horizon")),
                      lay_with=parse_lay_with(w, d.get("scene", {}), actions),
                      arm=parse_arm(w, d.get("robot", {})),
                      description=parse_description(w, d.get("description", "")),
                      source=where)


def _states(w: v.Where, d: Mapping[str, Any]) -> tuple[str, ...]:
    if "states" in d:
        states = d["states"]
        if not isinstance(states, list) or not states:
            raise w.error("states", f"must be a non-empty list of names, got {states!r}")
        return unique(w, "states", [v.text(w, "states", s) for s in states])
    return tuple(v.table(w, "regions", d["regions"]))






def _kinds(w: v.Where, raw: Any, folder: Path | None) -> dict[str, Any]:
    if raw is None:
        raise w.error("", "missing key 'kinds'")
    if isinstance(raw, list):
        names = unique(w, "kinds", [v.text(w, "kinds", k) for k in raw])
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



def _paper_states() -> tuple[str, ...]:
    return _paper().domain.states








