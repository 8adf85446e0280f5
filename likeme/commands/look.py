"""``likeme look FOLDER --frame N [--out FILE.png]``: an overlay picture of one frame."""

from __future__ import annotations

import argparse
from pathlib import Path

from likeme.base.errors import DataError
from likeme.commands.robot_options import add_domain_option, domain_spec
from likeme.perception import load_recording, overlay
from likeme.perception.overlay import write_png
from likeme.perception.watch import recording_background

HELP = "an overlay picture of one recorded frame: foreground, hand, object boxes, states"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("folder", help="a frame folder (see `likeme watch -h`)")
    parser.add_argument("--frame", type=int, required=True,
                        help="frame number N (the NNNNNN of NNNNNN.color.png), or -1 for "
                             "the background")
    parser.add_argument("--out", help="PNG to write (default look-NNNNNN.png here)")
    parser.add_argument("--tolerance-mm", type=float, default=15.0,
                        help="foreground tolerance [mm] (default 15)")
    add_domain_option(parser, default="the paper's")


def run(args: argparse.Namespace) -> int:
    if not 0 <= args.tolerance_mm < 1000:
        raise DataError(f"--tolerance-mm must be in [0, 1000), got {args.tolerance_mm}")
    rec = load_recording(args.folder)
    names = [rec.name(i) for i in range(len(rec))]
    if args.frame == -1:
        frame, name = rec.background, "background"
    else:
        numbers = [int(n) for n in names]
        if args.frame not in numbers:
            span = f"{numbers[0]}..{numbers[-1]}" if numbers else "(no frames)"
            raise DataError(f"{rec.folder}: no frame {args.frame}; frames: {span}")
        index = numbers.index(args.frame)
        frame, name = rec[index], names[index]
    bg = recording_background(rec, tolerance_mm=args.tolerance_mm)
    image, dets, seg = overlay(frame, camera=rec.camera, background=bg, domain=domain_spec(args))
    out = Path(args.out or f"look-{name}.png")
    if out.suffix.lower() != ".png":
        raise DataError(f"--out {out}: must end in .png")
    write_png(out, image)
    px = seg.step * seg.step
    print(f"{out}: frame {name}, {len(dets)} object(s); foreground "
          f"{int(seg.foreground.sum()) * px} px, skin {int(seg.skin.sum()) * px} px, hand "
          f"{int(seg.hand.sum()) * px} px (tolerance {bg.tolerance_mm:g} mm)")
    for i, d in enumerate(dets):
        extra = "" if i < rec.camera.max_objects else "  (beyond max_objects, ignored)"
        print(f"  {d.state:<9} centroid ({d.centroid[0]:+.3f}, {d.centroid[1]:+.3f}) m  "
              f"angle {d.angle:+.2f} rad  size {d.size[0]:.3f}x{d.size[1]:.3f} m  "
              f"height {d.height:.3f} m  {d.area_px} px{extra}")
    return 0
