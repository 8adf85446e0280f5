"""Multi-move recordings on the scripted robot's ray-caster: how often ``watch_scene``
reads every move right (kind, initial, final, motion, in order), with the appearance
model's re-identification, against the tracker's identities alone (no appearance model:
kinds given by which object the tracker followed).

Each case: the paper's three kinds on the table at seeded points (right, right, left);
the person places the lemon left, then the pear out. Seeds 0..N-1.

    .venv/bin/python benchmarks/scene_watch.py [--cases 12]
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from likeme.loops.explore.appearance_trials import fit_appearance
from likeme.perception import load_recording, save_recording
from likeme.perception.scene_watch import join_demonstrations, watch_scene
from likeme.testing import ScriptedRobot


def _case(seed: int, folder: Path, looks) -> tuple[bool, bool]:
    dom = ScriptedRobot().domain.domain
    pear, lemon, chicken = dom.kinds
    left, right, out = dom.states
    human = ScriptedRobot()
    human.reset({"p": (pear, right), "l": (lemon, right), "c": (chicken, left)}, seed=seed)
    background = human.observe_background()
    parts = [human.demonstrate("l", motion="place", target=left),
             human.demonstrate("p", motion="place", target=out)]
    rec = load_recording(save_recording(folder / f"rec{seed}", human.camera, background,
                                        join_demonstrations(parts)))
    want = [(right, left), (right, out)]
    seen = watch_scene(rec, appearance=looks)
    kinds = [o.guess.kind for o in seen.moves]
    with_looks = kinds == [lemon, pear] and [(o.track.initial, o.end)
                                             for o in seen.moves] == want
    tracks = watch_scene(rec)
    alone = [(o.track.initial, o.track.final) for o in tracks.moves] == want
    return with_looks, alone


def main() -> None:
    parser = argparse.ArgumentParser(allow_abbrev=False)
    parser.add_argument("--cases", type=int, default=12)
    args = parser.parse_args()
    looks = fit_appearance(ScriptedRobot(), trials=3, seed=1)
    with tempfile.TemporaryDirectory() as tmp:
        results = [_case(s, Path(tmp), looks) for s in range(args.cases)]
    a = sum(r[0] for r in results)
    b = sum(r[1] for r in results)
    print(f"every move read right: with appearance {a}/{args.cases}, "
          f"tracker identities alone {b}/{args.cases}")


if __name__ == "__main__":
    main()
