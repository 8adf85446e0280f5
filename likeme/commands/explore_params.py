"""``likeme explore`` on a domain with parameterised actions: those run with positions.

A parameterised action (``[actions.NAME] ranges``) is explored as the continuous model
learns it (``likeme.loops.param_trials.explore_continuous``: parameters drawn space-filling
from their ranges, positions before and after recorded), on one robot, after the other
actions' uniform exploration, into the same resumable log.
"""

from __future__ import annotations

import argparse
import json
from collections import Counter
from collections.abc import Callable
from typing import Any

__all__ = ["uniform"]


def uniform(args: argparse.Namespace, run_plain: Callable[[list[str] | None], Any]) -> Any:
    """The uniform exploration of ``args``: ``run_plain(actions)`` for the actions without
    ranges (``likeme.loops.explore.explore``), then the parameterised ones; one result."""
    from likeme.commands.robot_options import robot_factory
    from likeme.loops.explore import ExploreResult

    factory = robot_factory(args)
    spec = factory.spec()
    wanted = args.actions or list(spec.domain.actions)
    for a in wanted:
        spec.domain.index("action", a, where="--actions")
    ranged = [a for a in wanted if spec.actions[a].ranges]  # likeme.continuous.parameterised
    if not ranged:  # a discrete domain: the continuous layer is not even imported
        return run_plain(args.actions)
    from likeme.loops.param_trials import explore_continuous

    plain = [a for a in wanted if a not in ranged]
    first = run_plain(plain) if plain else None
    robot = factory()
    try:
        run = explore_continuous(robot, log=args.log, seed=args.seed, kinds=args.kinds,
                                 states=args.states, actions=ranged,
                                 trials=10 if args.trials is None else args.trials)
    finally:
        close = getattr(robot, "close", None)
        if callable(close):
            close()
    records = _records(run.log, ranged, args.kinds, args.states)
    seen = Counter((r["kind"], r["true_state"], r["next_state"]) for r in records
                   if r.get("true_state") not in (None, r["next_state"]))
    kept = len(records) - run.ran           # this run's planned trials found in the log
    if first is None:
        return ExploreResult(run.log, records, run.ran, kept, 0, seen)
    return ExploreResult(first.log, first.records + records, first.ran + run.ran,
                         first.reused + kept, first.torn_line, first.disagreements + seen)


def _records(log: Any, actions: list[str], kinds: list[str] | None,
             states: list[str] | None) -> list[dict[str, Any]]:
    out = []
    with open(log, encoding="utf-8") as fh:
        for line in fh:
            rec = json.loads(line) if line.strip() else {}
            if (rec.get("action") in actions and (kinds is None or rec["kind"] in kinds)
                    and (states is None or rec["state"] in states)):
                out.append(rec)
    return out
