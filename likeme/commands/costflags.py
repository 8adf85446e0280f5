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

__all__ = ["add_cost_arguments", "costs_from_args"]

_COST_FLAGS = (("reward", "reward"), ("cost_ask", "ask"), ("cost_fail", "fail"))


def add_cost_arguments(parser: argparse.ArgumentParser) -> None:
    g = parser.add_argument_group("act or ask (the planner)")
    g.add_argument("--tau", default=None, metavar="T",
                   help="act only if P(success) >= T, else ask the human (default 0.5); "
                        "short for --reward 1 --cost-ask 1-T --cost-fail 0")
    g.add_argument("--reward", default=None, metavar="R", help="worth of reaching the goal")
    g.add_argument("--cost-act", action="append", default=None, metavar="C|ACTION=C",
                   help="cost of each action the robot takes (repeat ACTION=C per action)")
    g.add_argument("--cost-ask", default=None, metavar="C",
                   help="cost of asking the human (who then reaches the goal for sure)")
    g.add_argument("--cost-fail", default=None, metavar="C",
                   help="cost of a failed task (e.g. the object off the table)")
    g.add_argument("--horizon", default=None, metavar="H",
                   help="steps the robot plans ahead (default: the domain file's, else 1)")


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
    flags: dict[str, Any] = {key: getattr(args, attr) for attr, key in _COST_FLAGS
                             if getattr(args, attr) is not None}
    if args.cost_act is not None:
        flags["act"] = _act(args.cost_act)
    if args.horizon is not None:
        flags["horizon"] = _int(args.horizon)
    if args.tau is not None:
        if flags.keys() - {"horizon"}:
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
