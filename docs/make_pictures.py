"""Draw the documentation's pictures into docs/images/ (committed; run again after a change
to the figures or the simulator):

    MUJOCO_GL=egl python docs/make_pictures.py

- dataflow.svg: explore -> learn -> watch -> infer -> act or ask, with what each step makes;
- fig5.png, fig6.png: the paper's Fig. 5 and Fig. 6 from the Gambit robot's own counts;
- strip.png: what the simulated robot saw of one demonstration (``likeme watch --overlay``).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import tempfile
from pathlib import Path

import matplotlib
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

__all__ = ["STEPS", "dataflow", "figures", "seen_strip", "main"]

OUT = Path(__file__).resolve().parent / "images"
#: (step, what it does, what it writes) in the order the data flows
STEPS = (
    ("explore", "the robot tries its\nown actions", "explore.jsonl"),
    ("learn", "P(X_f | X_i, A)\nper object kind", "model.json"),
    ("watch", "RGB-D frames of a\nperson -> states", "x_i, x_f, motion"),
    ("infer", "P(G | x_i, x_f)\nand a_MAP", "goal, action, P"),
    ("act or ask", "act if P >= tau,\nelse ask for help", "episode"),
)
#: [inch] one step's box
BOX_W, BOX_H, GAP = 1.9, 1.05, 0.55


def dataflow(path: Path) -> Path:
    """The five steps as boxes joined by arrows, the file or value each hands on under it."""
    width = len(STEPS) * BOX_W + (len(STEPS) - 1) * GAP + 0.2
    fig = Figure(figsize=(width, 2.1))
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_xlim(0, width)
    ax.set_ylim(0, 2.1)
    ax.axis("off")
    for i, (name, does, makes) in enumerate(STEPS):
        x = 0.1 + i * (BOX_W + GAP)
        ax.add_patch(FancyBboxPatch((x, 0.75), BOX_W, BOX_H, boxstyle="round,pad=0.02",
                                    fc="#e0f2f1", ec="#00796b", lw=1.5))
        ax.text(x + BOX_W / 2, 1.55, name, ha="center", va="center", fontsize=12,
                weight="bold", color="#004d40")
        ax.text(x + BOX_W / 2, 1.1, does, ha="center", va="center", fontsize=9)
        ax.text(x + BOX_W / 2, 0.45, makes, ha="center", va="center", fontsize=9,
                family="monospace", color="#555555")
        if i:
            ax.add_patch(FancyArrowPatch((x - GAP + 0.05, 1.27), (x - 0.05, 1.27),
                                         arrowstyle="-|>", mutation_scale=14, color="#00796b"))
    with matplotlib.rc_context({"svg.fonttype": "none", "svg.hashsalt": "likeme"}):
        fig.savefig(path, format="svg", metadata={"Date": None})
    return path


def figures(out: Path) -> list[Path]:
    """Fig. 5 and Fig. 6 of the paper from the Gambit robot's counts."""
    import likeme
    from likeme.experiments import fig5, fig6

    model = likeme.learn("gambit")
    return [fig5(model, out / "fig5.png"), fig6(model, out / "fig6.png")]


def seen_strip(path: Path, *, seed: int = 3) -> Path:
    """A person lifts the pear from left to right in the simulator; the robot watches."""
    from likeme import cli
    from likeme.perception import save_recording
    from likeme.world import Tabletop

    table = Tabletop()
    try:
        table.reset({"pear": ("pear", "left")}, seed=seed)
        background = table.observe_background()
        frames = table.demonstrate("pear", motion="place", target="right")
        camera = table.camera
    finally:
        table.close()
    with tempfile.TemporaryDirectory() as tmp:
        save_recording(Path(tmp) / "demo", camera, background, frames)
        with contextlib.redirect_stdout(io.StringIO()), \
                contextlib.redirect_stderr(io.StringIO()):
            status = cli.main(["watch", f"{tmp}/demo", "--overlay", f"{tmp}/seen"])
        if status:
            raise SystemExit("likeme watch failed")
        path.write_bytes((Path(tmp) / "seen" / "strip.png").read_bytes())
    return path


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, allow_abbrev=False,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, default=OUT, help="folder for the pictures")
    p.add_argument("--no-simulator", action="store_true",
                   help="skip strip.png (the one picture that runs MuJoCo)")
    args = p.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    made = [dataflow(args.out / "dataflow.svg"), *figures(args.out)]
    if not args.no_simulator:
        made.append(seen_strip(args.out / "strip.png"))
    for path in made:
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
