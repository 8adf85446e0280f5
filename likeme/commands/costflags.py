"""The planner's command-line flags, shared by the commands that decide: ``--tau`` (the
paper's threshold, the short form) or ``--reward``, ``--cost-act``, ``--cost-ask``,
``--cost-fail``, and ``--horizon``; the domain file's ``[costs]`` table and ``horizon`` are
the defaults the flags override."""

from __future__ import annotations

import argparse
from collections.abc import Mapping, Sequence
from typing import Any

from likeme.core import Costs, DataError
from likeme.core.decisions.inference import check_tau
from likeme.core.planning.costs import COST_TERMS

__all__ = ["add_cost_arguments", "costs_from_args"]


def add_cost_arguments(parser: argparse.ArgumentParser) -> None:
    """``--tau`` and one flag per ``likeme.core.planning.costs.COST_TERMS`` entry."""
    g = parser.add_argument_group("act or ask (the planner)")
    g.add_argument("--tau", default=None, metavar="T",
                   help="act only if P(success) >= T, else ask the human (default 0.5); "
                        "short for --reward 1 --cost-ask 1-T --cost-fail 0")
    for t in COST_TERMS:
        g.add_argument(t.flag, action="append" if t.per_action else "store", default=None,
                       metavar=t.metavar, help=t.help)


def _act(values: Sequence[str]) -> Any:
    per: dict[str, str] = {}
    for v in values:
        name, eq, cost = v.rpartition("=")
        if eq:
            per[name] = cost
        else:
            per["default"] = cost
    return per.get("default") if list(per) == ["default"] else per


def costs_from_args(args: argparse.Namespace, *, actions: Sequence[str],
                    file_costs: Mapping[str, Any] | None = None,
                    file_horizon: int | None = None) -> Costs:
    """Costs from the flags over the domain file's ``[costs]`` and ``horizon``; errors name
    the flag (or the file's key)."""
    base = dict(file_costs or {})
    if file_horizon is not None and "horizon" not in base:
        base["horizon"] = file_horizon
    file_part = Costs.from_mapping(base, actions=actions)  # the file's errors name its keys
    flags: dict[str, Any] = {}
    for t in COST_TERMS:
        raw = getattr(args, t.flag.removeprefix("--").replace("-", "_"))
        if raw is not None:
            flags[t.key] = _act(raw) if t.per_action else _int(raw) if t.steps else raw
    if args.tau is not None:
        if flags.keys() - {t.key for t in COST_TERMS if t.steps}:
            raise DataError("--tau is the short form of --reward/--cost-*: give one or the other")
        tau = check_tau(args.tau, name="--tau")
        return Costs.from_tau(tau, horizon=flags.get("horizon", file_part.horizon))
    if not flags:
        return file_part
    merged = {**base, **flags}
    return Costs.from_mapping(merged, actions=actions, flags=True)


def _int(raw: str) -> object:
    try:
        return int(raw)
    except ValueError:
        try:
            return float(raw)  # 2.5: Costs names it as not a whole number
        except ValueError:
            return raw
