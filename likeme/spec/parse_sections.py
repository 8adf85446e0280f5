"""A domain file's small sections: ``description``, ``[costs]``, ``[rules]``, ``horizon``,
``[scene]`` and ``[robot]``, each checked at the boundary."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from likeme.core.domain import Domain
from likeme.core.planning.costs import COST_KEYS
from likeme.core.tidying.rules import RuleSet
from likeme.spec import values as v
from likeme.spec.actions import ActionSpec

__all__ = ["parse_arm", "parse_costs", "parse_description", "parse_horizon",
           "parse_lay_with", "parse_rules"]


def parse_rules(w: v.Where, domain: Domain, raw: Any) -> dict[str, Any]:
    """The ``[rules]`` table, checked by the one rule parser (likeme.core.tidying.rules)."""
    rules = v.table(w, "rules", raw)
    RuleSet.from_dict(domain, rules, where=w.source)
    return {k: dict(r) if isinstance(r, Mapping) else r for k, r in rules.items()}


def parse_costs(w: v.Where, domain: Domain, raw: Any) -> dict[str, Any]:
    """The ``[costs]`` table: its keys and ``act``'s action names checked here (the values
    together, with any command-line flags over them, by likeme.core.costs when used)."""
    costs = dict(v.table(w, "costs", raw))
    v.keys(w, "costs", costs, COST_KEYS)
    act = costs.get("act")
    if isinstance(act, Mapping):
        for a in act:
            v.name(w, "costs.act", a, domain.actions, "action")
    return costs


def parse_horizon(w: v.Where, raw: Any) -> int | None:
    if raw is None:
        return None
    if isinstance(raw, bool) or not isinstance(raw, int) or raw < 1:
        raise w.error("horizon", f"must be a whole number >= 1, got {raw!r}")
    return raw


def parse_lay_with(w: v.Where, raw: Any, actions: Mapping[str, ActionSpec]) -> tuple[str, ...]:
    """``[scene] lay_with``: names of actions with a skill and a target (default none)."""
    scene = v.table(w, "scene", raw)
    v.keys(w, "scene", scene, ("lay_with",))
    names = scene.get("lay_with", [])
    if not isinstance(names, list):
        raise w.error("scene.lay_with", f"must be a list of action names, got {names!r}")
    aimed = [a for a, spec in actions.items() if spec.skill is not None]
    return tuple(v.name(w, "scene.lay_with", a, aimed, "action with a skill") for a in names)


def parse_arm(w: v.Where, raw: Any) -> str | None:
    """``[robot] arm``: the simulator's arm by name (default: none said, the simulator's)."""
    robot = v.table(w, "robot", raw)
    v.keys(w, "robot", robot, ("arm",))
    return None if "arm" not in robot else v.text(w, "robot.arm", robot["arm"])


def parse_description(w: v.Where, raw: Any) -> str:
    """The file's one-line description: a string (a table or a number is refused)."""
    if not isinstance(raw, str):
        raise w.error("description", f"must be a string, got {raw!r}")
    return raw
