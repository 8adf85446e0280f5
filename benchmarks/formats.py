"""Format timings, each beside a named peer in the same process:

- BIF/XMLBIF: likeme writing the paper model's network vs pgmpy (BIFReader,
  XMLBIFReader) and pyAgrum (loadBN) reading it back;
- ROS bags: ``likeme import-bag`` (read, decode, pair, write PNGs) vs rosbags alone
  reading and deserializing the same messages;
- LeRobot: ``likeme export-lerobot`` (video and --images) vs PyAV alone encoding the same
  colour frames.

    .venv/bin/python benchmarks/formats.py [--frames N]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "io"))

from bags import COLOR, DEPTH, INFO, write_bag  # noqa: E402

import likeme  # noqa: E402
from likeme.io.bag_import import import_bag  # noqa: E402
from likeme.io.formats import export_network  # noqa: E402
from likeme.io.lerobot import export_lerobot  # noqa: E402
from likeme.io.rosbag import open_bag  # noqa: E402
from likeme.io.video import Mp4Writer  # noqa: E402
from likeme.perception import Frame, look_at, save_recording  # noqa: E402
from likeme.perception.synthetic import Ellipsoid, demonstration, render  # noqa: E402

PEAR = Ellipsoid((0.05, 0.28, 0.03), (0.05, 0.03, 0.03), (120, 180, 60), yaw=0.5)


def best(fn, repeat: int = 3) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def bif(tmp: Path) -> None:
    import pyagrum as gum
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        from pgmpy.readwrite import BIFReader, XMLBIFReader
    model = likeme.learn("gambit")
    t_bif = best(lambda: export_network(model, tmp / "m.bif"))
    t_xml = best(lambda: export_network(model, tmp / "m.xml"))
    rows = [("likeme export (bif)", t_bif), ("likeme export (xmlbif)", t_xml),
            ("pgmpy BIFReader", best(lambda: BIFReader(str(tmp / "m.bif")).get_model(), 1)),
            ("pgmpy XMLBIFReader", best(lambda: XMLBIFReader(str(tmp / "m.xml")).get_model())),
            ("pyAgrum loadBN (bif)", best(lambda: gum.loadBN(str(tmp / "m.bif"))))]
    print("BIF, the paper's model (5 nodes; CPTs of 27 and 63 rows):")
    for name, t in rows:
        print(f"  {name:<24} {t * 1e3:8.2f} ms   x{t / t_bif:7.1f} of likeme's bif export")


def frames(n: int) -> tuple:
    cam = look_at((-0.5, 0.0, 1.5), (0.0, 0.0, 0.0), up=(1, 0, 0))  # 640 x 480
    bg = render(cam, rng=np.random.default_rng(1))
    fr = demonstration(cam, (PEAR,), mover=0, target=(0.05, -0.28), lifted=False,
                       rng=np.random.default_rng(3))
    fr = [Frame(color=f.color, depth=f.depth, time=i / 15) for i, f in
          enumerate((fr * (n // len(fr) + 1))[:n])]
    return cam, bg, fr


def bags(tmp: Path, cam, bg, fr) -> None:
    bag = write_bag(tmp / "bag", cam, bg, fr, storage="mcap")
    pose = tmp / "camera.json"
    cam.save(pose)
    k = [0]

    def ours() -> None:
        k[0] += 1
        import_bag(bag, tmp / f"rec{k[0]}", color=COLOR, depth=DEPTH, info=INFO, pose=pose)

    def peer() -> None:
        with open_bag(bag) as b:
            conns = [c for c in b.reader.connections if c.topic in (COLOR, DEPTH)]
            for _ in b.messages(conns):
                pass

    n = len(fr) + 1
    t_ours, t_peer = best(ours, 2), best(peer)
    print(f"ROS bag (MCAP, {n} colour+depth pairs, 640x480):")
    print(f"  likeme import-bag        {n / t_ours:8.1f} frames/s")
    print(f"  rosbags read+deserialize {n / t_peer:8.1f} frames/s   "
          f"(import = x{t_ours / t_peer:.1f} the time: decoding, pairing, two PNGs a frame)")


def lerobot(tmp: Path, cam, bg, fr) -> None:
    rec = save_recording(tmp / "demo", cam, bg, fr)
    k = [0]

    def ours(video: bool) -> None:
        k[0] += 1
        export_lerobot([rec], tmp / f"ds{k[0]}", video=video)

    def peer() -> None:
        with Mp4Writer(tmp / f"peer{k[0]}.mp4", width=cam.width, height=cam.height, fps=15) as w:
            for f in fr:
                w.write(f.color)
        k[0] += 1

    n = len(fr)
    t_v, t_i, t_p = best(lambda: ours(True), 2), best(lambda: ours(False), 2), best(peer, 2)
    print(f"LeRobot export ({n} frames, 640x480, perception included):")
    print(f"  likeme export-lerobot (video)   {n / t_v:8.1f} frames/s")
    print(f"  likeme export-lerobot --images  {n / t_i:8.1f} frames/s")
    print(f"  PyAV H.264 encode alone         {n / t_p:8.1f} frames/s   "
          f"(export = x{t_v / t_p:.1f})")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, allow_abbrev=False,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--frames", type=int, default=60, help="frames in the bag and recording")
    args = p.parse_args()
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        bif(tmp)
        cam, bg, fr = frames(args.frames)
        bags(tmp, cam, bg, fr)
        lerobot(tmp, cam, bg, fr)


if __name__ == "__main__":
    main()
