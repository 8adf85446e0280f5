"""What the report's "what the robot saw" strips cost, against the work beside them.

For each of the paper's watched demonstrations (``make demo``'s executed Table I: every
kind, motion and interesting demonstration, seed 0), the simulated human demonstrates,
perception watches the frames, and the strip of ``likeme watch --overlay`` is drawn and
written as the report writes it (``likeme.loops.seen.write_strip``). Prints the CPU time [s] of each
stage summed over the demonstrations, the strip's share of the watch + demonstration, and
the strips' total size. CPU time is the process's (all threads); ``make demo`` spreads the
demonstrations over its two workers.

    .venv/bin/python benchmarks/report_strips.py [--kinds pear lemon chicken]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from likeme.base.seeds import trial_seed
from likeme.core import demonstrations
from likeme.loops.seen import write_strip
from likeme.loops.trial import OBJECT, start_scene
from likeme.perception import watch


def main() -> None:
    from likeme.world import Tabletop

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    parser.add_argument("--kinds", nargs="*", default=None, help="default: every kind")
    args = parser.parse_args()
    robot = Tabletop()
    dom = robot.domain.domain
    cpu = {"demonstrate": 0.0, "watch": 0.0, "strip": 0.0}
    size, n = 0, 0
    with tempfile.TemporaryDirectory() as folder:
        for kind in args.kinds or dom.kinds:
            for motion in dom.motions:
                for initial, final in demonstrations(dom):
                    t0 = time.process_time()
                    background = start_scene(robot, kind, initial, seed=trial_seed(
                        0, "demonstrate", kind, initial, final, motion))
                    frames = robot.demonstrate(OBJECT, motion=motion, target=final)
                    t1 = time.process_time()
                    seen = watch(frames, camera=robot.camera, background=background,
                                 domain=robot.domain)
                    t2 = time.process_time()
                    path = write_strip(Path(folder) / f"demo{n:02d}.png", frames, seen,
                                       camera=robot.camera, background=background,
                                       domain=robot.domain)
                    t3 = time.process_time()
                    for stage, took in zip(cpu, (t1 - t0, t2 - t1, t3 - t2), strict=True):
                        cpu[stage] += took
                    size, n = size + path.stat().st_size, n + 1
    robot.close()
    print(f"{n} demonstrations, CPU time [s]: " + ", ".join(f"{k} {v:.2f}" for k, v in cpu.items()))
    print(f"strip / watch = {cpu['strip'] / cpu['watch']:.2f}; strip / (demonstrate + watch) = "
          f"{cpu['strip'] / (cpu['demonstrate'] + cpu['watch']):.3f}")
    print(f"strips: {size / 1e6:.2f} MB in all, {size / n / 1e3:.0f} kB each")


if __name__ == "__main__":
    main()
