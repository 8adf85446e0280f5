"""Frames per second of the per-frame perception pipeline at 640x480 on one core.

The pipeline is everything ``watch`` does per frame: depth background subtraction, skin
classification, hand removal, connected components, back-projection, boxes, states and
tracking. Frames are made first (not timed): a scripted ray-cast demonstration (three
objects and a forearm reaching in) and, when ``likeme.world`` runs, a simulated human's
demonstration. The peer, in the same process, is the plain OpenCV way to blobs on the same
grid (``opencv_labelling``: foreground, median, closing, ``cv2.connectedComponentsWithStats``);
the ratio says what the whole pipeline costs on top of labelling alone. Each set is watched
``--repeat`` times; the best run counts. The whole pipeline (the target's row) is watched
``3 x --repeat`` times per case, in rounds that take the four cases (two sets, two grids)
in turn, so that a burst of other load spoils one run of each case rather than every run
of one (the best of consecutive runs could not escape a burst of about a second, which
this VM has). ``--step 1`` is the full-resolution grid, the
default ``2`` the 320x240 grid the library uses. Both process CPU time and wall-clock time
are printed (on a shared machine CPU time is the fairer figure; on an idle one they agree).

    OPENBLAS_NUM_THREADS=1 MUJOCO_GL=egl .venv/bin/python benchmarks/perception.py \
        [--repeat 5] [--no-sim]
"""

from __future__ import annotations

import argparse
import time

import cv2
import numpy as np

from likeme.perception import Background, SkinModel, Tracker, detect, look_at, segment, watch
from likeme.perception.segment import MIN_DEPTH_MM
from likeme.perception.synthetic import Ellipsoid, demonstration, render

OBJECTS = (Ellipsoid((0.05, 0.28, 0.03), (0.05, 0.03, 0.03), (120, 180, 60), yaw=0.5),
           Ellipsoid((-0.2, -0.25, 0.04), (0.04, 0.04, 0.04), (230, 210, 40)),
           Ellipsoid((0.3, -0.1, 0.035), (0.06, 0.035, 0.035), (160, 100, 50), yaw=-1.0))


def synthetic_set():
    camera = look_at((-0.5, 0.0, 1.5), (0.0, 0.0, 0.0), up=(1, 0, 0))
    rng = np.random.default_rng(0)
    frames = demonstration(camera, OBJECTS, mover=0, target=(0.05, -0.28), lifted=True,
                           rng=rng)
    return "ray-cast place demo", camera, render(camera, rng=rng, noise_mm=2.0), frames


def simulator_set():
    from likeme.world import Tabletop

    table = Tabletop()
    table.reset({"pear": ("pear", "left"), "lemon": ("lemon", "right"),
                 "chicken": ("chicken", "right")}, seed=3)
    background = table.observe_background()
    frames = table.demonstrate("lemon", motion="push", target="left")
    camera = table.camera
    table.close()
    return "simulator push demo", camera, background, frames


def best_of(fn, repeat: int) -> tuple[float, float]:
    """(process CPU seconds, wall seconds) of the best of ``repeat`` runs (best by CPU)."""
    best = (float("inf"), float("inf"))
    for _ in range(repeat):
        c0, w0 = time.process_time(), time.perf_counter()
        fn()
        best = min(best, (time.process_time() - c0, time.perf_counter() - w0))
    return best


#: Runs of the whole pipeline per case, in rounds over the four cases, per ``--repeat``:
#: the target row, so it gets three times the stages' runs (about 2 s in all).
WATCH_ROUNDS = 3
_CLOSE = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (5, 5))


def opencv_labelling(frame, bg, step: int):
    """The peer: the plain OpenCV way to blobs on the same grid -- the depth foreground,
    its median, a 5x5 closing and ``cv2.connectedComponentsWithStats`` (no skin, hands,
    points or states; what round 1 labelled its masks with)."""
    depth = np.ascontiguousarray(frame.depth[::step, ::step])
    raw = ((depth < bg.threshold(step)) & (depth >= MIN_DEPTH_MM)).view(np.uint8)
    closed = cv2.morphologyEx(cv2.medianBlur(raw, 3), cv2.MORPH_CLOSE, _CLOSE)
    return cv2.connectedComponentsWithStats(closed, connectivity=8)


def stages(camera, bg, frames, step: int, repeat: int) -> list[tuple[str, tuple[float, float]]]:
    skin = SkinModel.default()
    t_fg = best_of(lambda: [bg.foreground(f.depth, step=step) for f in frames], repeat)
    t_seg = best_of(lambda: [segment(f, camera=camera, background=bg, skin=skin, step=step)
                             for f in frames], repeat)
    t_det = best_of(lambda: [detect(f, camera=camera, background=bg, skin=skin, step=step)
                             for f in frames], repeat)
    dets = [detect(f, camera=camera, background=bg, skin=skin, step=step) for f in frames]

    def track() -> None:
        tracker = Tracker(max_objects=camera.max_objects)
        for i, d in enumerate(dets):
            tracker.update(i, d)

    t_track = best_of(track, repeat)
    t_cv = best_of(lambda: [opencv_labelling(f, bg, step) for f in frames], repeat)
    return [("peer: OpenCV labelling with statistics", t_cv),
            ("foreground (depth vs background)", t_fg),
            ("segment (+ skin, hands, components)", t_seg),
            ("detect (+ back-projection, boxes, states)", t_det),
            ("tracking only", t_track)]


def watch_rounds(cases, repeat: int) -> list[tuple[float, float]]:
    """The best of ``repeat`` runs of ``watch`` for each case (camera, bg, frames, step),
    the cases taken in turn in each round: a burst of other load on the machine (this VM
    has bursts lasting about a second) then spoils one run of every case rather than every
    run of one."""
    skin = SkinModel.default()
    best = [(float("inf"), float("inf"))] * len(cases)
    for _ in range(repeat):
        for i, (camera, bg, frames, step) in enumerate(cases):
            t = best_of(lambda c=camera, b=bg, f=frames, s=step: watch(
                f, camera=c, background=b, skin=skin, step=s), 1)
            best[i] = min(best[i], t)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--no-sim", action="store_true", help="skip the simulator's frames")
    args = parser.parse_args()
    cv2.setNumThreads(1)
    sets = [synthetic_set()]
    if not args.no_sim:
        try:
            sets.append(simulator_set())
        except Exception as exc:  # noqa: BLE001 - the benchmark still runs without a GPU/EGL
            print(f"(simulator frames skipped: {type(exc).__name__}: {exc})")
    print(f"perception per frame, 640x480, one core (cv2.setNumThreads(1)), best of "
          f"{args.repeat}; process CPU time (what other load on a shared machine inflates "
          f"least) and wall-clock time; targets >= 700 frames/s at grid step 2, >= 300 at 1")
    cases = [(name, camera, Background.from_frames([background]), frames, step)
             for name, camera, background, frames in sets for step in (2, 1)]
    watched = watch_rounds([c[1:] for c in cases], WATCH_ROUNDS * args.repeat)
    for (name, camera, bg, frames, step), t_watch in zip(cases, watched, strict=True):
        print(f"\n{name}: {len(frames)} frames, grid step {step}")
        print(f"  {'stage':<44}{'CPU ms':>8}{'CPU fps':>9}{'wall fps':>10}")
        rows = [*stages(camera, bg, frames, step, args.repeat),
                ("watch: whole per-frame pipeline", t_watch)]
        n = len(frames)
        for stage, (cpu, wall) in rows:
            print(f"  {stage:<44}{cpu / n * 1e3:8.2f}{n / cpu:9.0f}{n / wall:10.0f}")
        ratio = rows[-1][1][0] / rows[0][1][0]
        print(f"  whole pipeline / the peer's labelling alone: {ratio:.2f}x the CPU time")

if __name__ == "__main__":
    main()
