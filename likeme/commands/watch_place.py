"""``likeme watch FOLDER --model M.json``: where each moved object was meant to go.

With a model file that holds a continuous model (``likeme learn`` of a log with
positions), every object the recording shows moving gets the goal posterior of its
place, from its first and last centroids (``likeme.continuous.infer_place``): the point
the robot would aim for, the posterior's mode and spread. The object's kind is its
appearance guess (``--appearance``), else ``--kind``.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

import numpy as np

from likeme.base.errors import DataError, ModelFileError

__all__ = ["add_arguments", "goals", "line"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--model", metavar="M.json", default=None,
                        help="a model file with a continuous model: also infer the point "
                             "each moved object was meant to go to")
    parser.add_argument("--kind", default=None,
                        help="with --model: the moved objects' kind (default: the "
                             "--appearance guess)")


def goals(args: argparse.Namespace, scene: Any) -> dict[str, dict[str, Any]]:
    """Object name -> its goal (``aim``, ``map``, ``mean``, ``sd``, ``tolerance``, kind),
    for the moved objects; {} without --model."""
    if args.model is None:
        if args.kind is not None:
            raise DataError("--kind names the moved objects' kind for --model; give --model")
        return {}
    from likeme.continuous import infer_place, load_continuous
    model = load_continuous(args.model)
    if model is None:
        raise ModelFileError(f"{args.model}: has no continuous model (learn it from a log "
                             "with positions and parameters)")
    out = {}
    for m in scene.moves:
        kind = args.kind or (None if m.guess is None else m.guess.kind)
        if kind is None:
            raise DataError("--model needs the moved object's kind: give --kind or "
                            "--appearance")
        t = m.track
        g = infer_place(model, kind=kind, start=np.asarray(t.centroid_start),
                        end=np.asarray(t.centroid_end))
        out[m.name] = {"kind": kind, "aim": [round(float(c), 4) for c in g.aim_],
                       "map": [round(float(c), 4) for c in g.map_],
                       "mean": [round(float(c), 4) for c in g.mean_],
                       "sd": [round(math.sqrt(max(float(g.cov_[i, i]), 0.0)), 4)
                              for i in range(2)],
                       "tolerance": g.tolerance}
    return out


def line(name: str, goal: dict[str, Any]) -> str:
    """One line of the table: where ``name`` was meant to go."""
    a, sd = goal["aim"], goal["sd"]
    return (f"    goal of {name} ({goal['kind']}): within {goal['tolerance'] * 100:g} cm of "
            f"({a[0]:+.3f}, {a[1]:+.3f}) m (sd {sd[0] * 100:.1f} x {sd[1] * 100:.1f} cm)")
