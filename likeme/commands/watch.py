"""``likeme watch FOLDER [--json]``: what happened in a recorded demonstration."""

from __future__ import annotations

import argparse
import json
import sys

from likeme.commands.robot_options import add_domain_option, domain_spec
from likeme.core.errors import DataError
from likeme.perception import load_recording, watch
from likeme.perception.watch import recording_background

HELP = "what happened in a recorded demonstration: per object its states and motion"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("folder", help="a frame folder (camera.json, background.*.png, "
                                       "NNNNNN.color.png / NNNNNN.depth.png)")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    parser.add_argument("--tolerance-mm", type=float, default=15.0,
                        help="foreground: nearer than the background by more than this "
                             "(default 15)")
    parser.add_argument("--lift", type=float, default=0.03,
                        help="rise [m] above rest that makes a motion a place (default 0.03)")
    parser.add_argument("--track", action="store_true",
                        help="also print every object's centroid per frame")
    add_domain_option(parser, default="the paper's")


def run(args: argparse.Namespace) -> int:
    if not 0 <= args.tolerance_mm < 1000 or not 0 < args.lift < 1:
        raise DataError(f"--tolerance-mm must be in [0, 1000) and --lift in (0, 1) m, got "
                        f"{args.tolerance_mm} and {args.lift}")
    rec = load_recording(args.folder)
    bg = recording_background(rec, tolerance_mm=args.tolerance_mm)
    result = watch(rec, background=bg, lift_threshold=args.lift, domain=domain_spec(args))
    for index, reason in result.skipped:
        print(f"likeme watch: warning: frame {rec.name(index)} skipped: {reason}",
              file=sys.stderr)
    if args.json:
        out = result.to_json()
        if args.track:
            for obj, o in zip(out["objects"], result.objects, strict=True):
                obj["track"] = [[i, None if c is None else list(c)] for i, c in o.track]
        print(json.dumps(out, indent=1))
        return 0
    print(f"{rec.folder}: {result.frames_used} frames used, {result.frames_skipped} skipped, "
          f"{len(result.objects)} object(s)")
    for o in result.objects:
        hidden = "" if o.seen_at_end else "  (not seen at the end)"
        print(f"  object {o.id}: {o.initial:>9} -> {o.final:<9}  {o.motion:<5}  "
              f"({o.centroid_start[0]:+.3f}, {o.centroid_start[1]:+.3f}) -> "
              f"({o.centroid_end[0]:+.3f}, {o.centroid_end[1]:+.3f}) m  "
              f"max lift {o.max_lift:.3f} m{hidden}")
        if args.track:
            for i, c in o.track:
                where = "not seen" if c is None else f"({c[0]:+.3f}, {c[1]:+.3f})"
                print(f"    {rec.name(i)}  {where}")
    return 0
