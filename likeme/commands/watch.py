"""``likeme watch FOLDER [--json] [--overlay DIR]``: what happened in a recorded demonstration."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from likeme.base.errors import DataError, FrameError
from likeme.commands import watch_place
from likeme.commands.robot_options import add_domain_option, domain_spec
from likeme.perception import Background, load_recording, overlay
from likeme.perception.appearance import read_appearance
from likeme.perception.overlay import strip, strip_frames, write_png
from likeme.perception.scene_watch import SeenObject, watch_scene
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
    parser.add_argument("--appearance", metavar="FILE", default=None,
                        help="appearance model (likeme fit-appearance): report each "
                             "object's kind and its probability (default: kinds unknown)")
    parser.add_argument("--overlay", metavar="DIR",
                        help="write DIR/strip.png (a few overlay frames under what was read: "
                             "hand, objects, states, motion) and DIR/NNNNNN.overlay.png")
    add_domain_option(parser, default="the paper's")
    watch_place.add_arguments(parser)   # --model: the goal of each move as a place


def run(args: argparse.Namespace) -> int:
    if not 0 <= args.tolerance_mm < 1000 or not 0 < args.lift < 1:
        raise DataError(f"--tolerance-mm must be in [0, 1000) and --lift in (0, 1) m, got "
                        f"{args.tolerance_mm} and {args.lift}")
    rec = load_recording(args.folder)
    bg = recording_background(rec, tolerance_mm=args.tolerance_mm)
    looks = None if args.appearance is None else read_appearance(args.appearance)
    if looks is not None:
        looks.check_kinds(domain_spec(args).domain.kinds, where=args.appearance)
    scene = watch_scene(rec, appearance=looks, background=bg, lift_threshold=args.lift,
                        domain=domain_spec(args))
    result = scene.watch
    places = watch_place.goals(args, scene)
    for index, reason in result.skipped:
        print(f"likeme watch: warning: frame {rec.name(index)} skipped: {reason}",
              file=sys.stderr)
    for warning in result.warnings:
        print(f"likeme watch: warning: {warning}", file=sys.stderr)
    if args.overlay:
        _write_overlays(Path(args.overlay), rec, bg, result, domain_spec(args))
    if args.json:
        out = scene.to_scene()
        for obj in out["objects"]:
            if obj["name"] in places:
                obj["goal"] = places[obj["name"]]
        if args.track:
            for obj, o in zip(out["objects"], result.objects, strict=True):
                obj["track"] = [[i, None if c is None else list(c)] for i, c in o.track]
        print(json.dumps(out, indent=1))
        return 0
    print(f"{rec.folder}: {result.frames_used} frames used, {result.frames_skipped} skipped, "
          f"{len(result.objects)} object(s)")
    for n, m in enumerate(scene.moves, start=1):
        assert m.moved_at is not None   # a move has the frame it began (SceneWatch.moves)
        print(f"  move {n} (from frame {rec.name(m.moved_at)}): {m.name} "
              f"{_kind(m)} {m.track.initial} -> {m.end} ({m.motion})")
        if m.name in places:
            print(watch_place.line(m.name, places[m.name]))
    for s, o in zip(scene.objects, result.objects, strict=True):
        hidden = ("" if o.seen_at_end else "  (not seen at the end)") + \
            (f"  confidence {o.confidence:.2f}"
             + (f"  UNCERTAIN ({', '.join(o.doubts)}): ask" if o.uncertain else ""))
        print(f"  object {o.id} ({s.name}, {_kind(s)}): {o.initial:>9} -> {s.end:<9}  "
              f"{s.motion:<5}  "
              f"({o.centroid_start[0]:+.3f}, {o.centroid_start[1]:+.3f}) -> "
              f"({o.centroid_end[0]:+.3f}, {o.centroid_end[1]:+.3f}) m  "
              f"max lift {o.max_lift:.3f} m{hidden}")
        if args.track:
            for i, c in o.track:
                where = "not seen" if c is None else f"({c[0]:+.3f}, {c[1]:+.3f})"
                print(f"    {rec.name(i)}  {where}")
    return 0


def _write_overlays(folder: Path, rec, bg: Background, result, domain) -> None:
    """The strip and the overlay frames it shows, as PNGs in ``folder`` (created)."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise DataError(f"{folder}: cannot create the overlay folder ({exc.strerror})") from None
    write_png(folder / "strip.png", strip(rec, result, camera=rec.camera, background=bg,
                                          domain=domain))
    for i in strip_frames(len(rec)):
        try:
            pic = overlay(rec[i], camera=rec.camera, background=bg, domain=domain).image
        except FrameError:
            continue
        write_png(folder / f"{rec.name(i)}.overlay.png", pic)
    print(f"likeme watch: overlays written to {folder}", file=sys.stderr)


def _kind(seen: SeenObject) -> str:
    g = seen.guess
    if g is None:
        return "kind ?"
    return f"{g.kind} p={g.p:.2f}" + (" AMBIGUOUS: will ask" if g.ambiguous else "")
