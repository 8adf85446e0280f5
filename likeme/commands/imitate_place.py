"""``likeme imitate M.json`` when the model file holds a continuous model: imitate a place.

The demonstration's positions come from the recording (``--recording FOLDER``: the moved
object's first and last centroids) or from the scripted human (``--from STATE``, ``--to
STATE`` or ``--to X,Y``: a point on the table, ``--motion``), seen by the robot's camera;
the robot's own object lies in ``--robot-from`` (a state; default where the human's
started). The loop is ``likeme.loops.imitate_place``; ``--tolerance R`` [m] the goal's.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from likeme.base.errors import DataError, UnknownNameError

__all__ = ["add_arguments", "model_of", "run", "story"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--tolerance", default=None, metavar="R",
                        help="with a continuous model: the goal point's tolerance [m] "
                             "(default 0.03)")


def model_of(args: argparse.Namespace) -> Any:
    """The continuous model inside ``args.model`` when it is a model file that has one
    (and no --scene); else None (the discrete ``likeme imitate``)."""
    path = Path(str(args.model))
    if getattr(args, "scene", None) is not None or path.suffix != ".json" or not path.is_file():
        return None
    from likeme.continuous import load_continuous
    return load_continuous(path)


def story(ep: Any) -> list[str]:
    """The episode told in a few lines."""
    d = ep.to_dict()
    g, act = d["goal"], d["action"]
    params = ", ".join(f"{k} = {v:g}" for k, v in act["params"].items())
    lines = [f"robot saw: the {ep.kind} moved ({ep.seen.start[0]:+.3f}, {ep.seen.start[1]:+.3f})"
             f" -> ({ep.seen.end[0]:+.3f}, {ep.seen.end[1]:+.3f}) m"
             + (f"; uncertain ({', '.join(ep.seen.doubts)})" if ep.seen.doubts else ""),
             f"goal: within {g['tolerance'] * 100:g} cm of ({g['aim'][0]:+.3f}, "
             f"{g['aim'][1]:+.3f})",
             f"its own object is at ({ep.own[0]:+.3f}, {ep.own[1]:+.3f})",
             f"best action: {act['name']} ({params}), P(success) = {d['p_success']:.2f} "
             f"[{d['p_interval'][0]:.2f}, {d['p_interval'][1]:.2f}]: {d['reason']}",
             "robot: asks the human, who puts it there" if ep.performer == "human"
             else f"robot: {act['name']}"]
    end = ep.final_true or ep.final
    where = "not seen" if end is None else f"({end[0]:+.3f}, {end[1]:+.3f})"
    lines.append(f"the {ep.kind} ends at {where}, {ep.error * 100:.1f} cm from where the "
                 f"human put it: " + ("success" if ep.success else "not the goal"))
    return lines


def run(args: argparse.Namespace, model: Any) -> int:
    from likeme.commands.infer_place import _tolerance, is_position, parse_position
    from likeme.commands.robot_options import robot_factory
    from likeme.core import check_tau
    from likeme.loops.imitate_place import imitate_place, seen_at, seen_recording, seen_scripted
    from likeme.robot import check_model_domain

    robot = robot_factory(args)()
    try:
        spec = robot.domain
        check_model_domain(model.spec.domain, spec)
        dom = spec.domain
        kind = args.kind or dom.kinds[0]
        dom.index("kind", kind, where="--kind")
        tau = 0.5 if args.tau is None else check_tau(args.tau)
        motion = args.motion
        if motion is not None and motion not in spec.motions:
            raise UnknownNameError("motion", motion, list(spec.motions), where="--motion")
        if args.recording is not None:
            if args.initial is not None or args.final is not None:
                raise DataError("--from/--to script the human; with --recording the robot "
                                "watches what the human did")
            seen = seen_recording(args.recording, domain=spec)
            initial = spec.state_of(seen.start)
        else:
            initial = args.initial or dom.start_states[0]
            dom.index("state", initial, where="--from")
            how = motion or spec.motion(lifted=True) or next(iter(spec.motions))
            if is_position(args.final):
                if not callable(getattr(robot, "demonstrate_at", None)):
                    raise DataError("--to X,Y needs a human that puts an object at a point "
                                    "(demonstrate_at); give --to STATE")
                seen = seen_at(robot, kind=kind, initial=initial, motion=how,
                               point=model.on_table(parse_position(args.final, "--to"),
                                                    name="--to"), seed=args.seed)
            else:
                final = args.final or next(s for s in dom.start_states if s != initial)
                dom.index("state", final, where="--to")
                seen = seen_scripted(robot, kind=kind, initial=initial, final=final,
                                     motion=how, seed=args.seed)
        own = args.robot_from or initial
        dom.index("state", own, where="--robot-from")
        ep = imitate_place(model, robot, kind=kind, seen=seen, robot_from=own, tau=tau,
                           tolerance=_tolerance(args.tolerance), seed=args.seed + 1,
                           motion=motion)
    finally:
        close = getattr(robot, "close", None)
        if callable(close):
            close()
    print(json.dumps(ep.to_dict()) if args.json else "\n".join(story(ep)))
    return 0

