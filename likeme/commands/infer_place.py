"""``likeme infer MODEL --kind K --from X,Y --to X,Y``: a demonstration's goal as a place.

When ``--from`` and ``--to`` are positions (``X,Y`` in metres, table frame) and the model
file holds a continuous model (``likeme learn`` of a log with positions), the goal is a
point with a tolerance: its posterior (the most probable point, the mean and covariance),
the action and parameters the robot uses from its own object's position
(``--robot-from``, default ``--from``; every point on the table), the predicted
success with its interval, and the decision (the one act-or-ask rule, threshold ``--tau``).
"""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

import numpy as np

from likeme.base.errors import DataError, ModelFileError
from likeme.core import check_tau

__all__ = ["is_position", "parse_position", "run", "result_dict", "PAPER_TAU"]

#: The act-or-ask threshold when --tau is not given: the paper's.
PAPER_TAU = 0.5


def is_position(text: str | None) -> bool:
    """Whether a --from/--to value is a position ``X,Y`` rather than a state name."""
    if text is None or text.count(",") != 1:
        return False
    try:
        [float(p) for p in text.split(",")]
    except ValueError:
        return False
    return True


def parse_position(text: str, flag: str) -> np.ndarray:
    """``X,Y`` [m] -> (2,); DataError naming the flag and the value."""
    try:
        xy = np.array([float(p) for p in text.split(",")])
    except ValueError:
        xy = np.array([math.nan])
    if xy.shape != (2,) or not np.isfinite(xy).all():
        raise DataError(f"{flag} {text!r}: give a position X,Y in metres (e.g. 0.1,-0.2)")
    return xy


def _tolerance(text: str | None) -> float:
    from likeme.continuous import GOAL_TOLERANCE
    if text is None:
        return GOAL_TOLERANCE
    try:
        r = float(text)
    except ValueError:
        r = math.nan
    if not (math.isfinite(r) and 0 < r <= 1):
        raise DataError(f"--tolerance {text!r}: give a radius in metres in (0, 1], e.g. 0.03")
    return r


def result_dict(decision: Any, *, kind: str, start: np.ndarray, end: np.ndarray,
                robot_start: np.ndarray, tau: float) -> dict[str, Any]:
    """The decision as the JSON object ``--json`` prints."""
    g, c = decision.goal, decision.choice

    def pt(a: np.ndarray) -> list[float]:
        return [round(float(x), 5) for x in a]

    return {"kind": kind, "from": pt(start), "to": pt(end), "robot_from": pt(robot_start),
            "goal": {"map": pt(g.map_), "mean": pt(g.mean_), "aim": pt(g.aim_),
                     "cov": [[float(x) for x in row] for row in np.round(g.cov_, 10)],
                     "tolerance": g.tolerance},
            "action": {"name": c.action, "params": c.params},
            "p_success": round(c.p_success, 6),
            "p_interval": [round(c.p_interval[0], 6), round(c.p_interval[1], 6)],
            "n_trials": round(c.n_trials, 3), "tau": tau,
            "ask_human": decision.ask_human, "reason": decision.reason}


def _describe(r: dict[str, Any]) -> str:
    g = r["goal"]
    sd = [math.sqrt(max(g["cov"][i][i], 0.0)) * 100 for i in range(2)]
    act = r["action"]
    params = ", ".join(f"{k} = {v:g}" for k, v in act["params"].items())
    verdict = (f"ask the human ({r['reason']})" if r["ask_human"]
               else f"{act['name']} ({r['reason']})")
    return "\n".join([
        f"{r['kind']}: demonstrated ({r['from'][0]:g}, {r['from'][1]:g}) -> "
        f"({r['to'][0]:g}, {r['to'][1]:g}); robot's object at "
        f"({r['robot_from'][0]:g}, {r['robot_from'][1]:g})",
        f"goal: a point within {g['tolerance'] * 100:g} cm of ({g['aim'][0]:.3f}, "
        f"{g['aim'][1]:.3f}) (posterior mode ({g['map'][0]:.3f}, {g['map'][1]:.3f}), "
        f"sd {sd[0]:.1f} x {sd[1]:.1f} cm)",
        f"best action: {act['name']} ({params}): P(success) = {r['p_success']:.3f} "
        f"[{r['p_interval'][0]:.3f}, {r['p_interval'][1]:.3f}] on {r['n_trials']:.0f} "
        f"nearby trials, tau = {r['tau']:g}",
        f"decision: {verdict}"])


def run(args: argparse.Namespace) -> int:
    """The continuous branch of ``likeme infer``."""
    from likeme.continuous import decide_place, load_continuous
    model = load_continuous(args.model)
    if model is None:
        raise ModelFileError(f"{args.model}: has no continuous model (learn it from a log "
                             "with positions and parameters), so --from/--to must be states")
    if args.kind is None or args.final is None:
        raise DataError("give --kind K and --to X,Y with --from X,Y")
    start = model.on_table(parse_position(args.initial, "--from"), name="--from")
    end = model.on_table(parse_position(args.final, "--to"), name="--to")
    own = (start if args.robot_from is None else
           model.on_table(parse_position(args.robot_from, "--robot-from"), name="--robot-from"))
    tau = PAPER_TAU if args.tau is None else check_tau(args.tau, name="--tau")
    decision = decide_place(model, kind=args.kind, start=start, end=end, robot_start=own,
                            tolerance=_tolerance(args.tolerance), tau=tau)
    result = result_dict(decision, kind=args.kind, start=start, end=end, robot_start=own,
                         tau=tau)
    print(json.dumps(result) if args.json else _describe(result))
    return 0
