"""``likeme imitate ... --teacher DEMOS.jsonl [--budget N]``: the demonstration watched
joins the teacher's record, and N directed trials go where the record says the person's
next decisions lie (likeme.loops.teacher_loop) before the robot decides."""

from __future__ import annotations

import argparse
from typing import Any

__all__ = ["spend_for_teacher"]


def spend_for_teacher(args: argparse.Namespace, episode: Any, tau: float,
                      prior: float | str | None, factory: Any) -> list[str]:
    """One step of the teacher policy for ``episode`` (what the robot saw); the lines told.
    ``prior``: the decisions' --prior, also the belief the trials are chosen with (None:
    the directed default)."""
    from likeme.loops.explore.directed import DEFAULT_BELIEF
    from likeme.loops.teacher_loop import teacher_step

    seen = episode.seen
    step = teacher_step(factory, log=args.model, demonstrations=args.teacher,
                        demo=(episode.kind, seen.initial, seen.final),
                        budget=0 if args.budget is None else args.budget,
                        domain=factory.spec().domain, seed=args.seed,
                        prior=DEFAULT_BELIEF if prior is None else prior, tau=tau)
    return step.lines() + (["then it watches again and decides:"] if step.ran else [])
