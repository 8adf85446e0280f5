"""How often perception reads a demonstration right, over a seeded corpus of demonstrations.

Two renderers make the corpus, each demonstration drawn from its own seed:

- the procedural ray-caster (``likeme.perception.corpus``, cheap): grasp style (side,
  top with the palm over the object, fingertip pinch; pushes with the flat hand or the
  fingertips) x kind (lemon, pear, chicken and a skin-coloured kind) x a camera pose drawn
  around the table (height 1.35-1.8 m, 0-0.45 m off centre, tilted to look at it) x one to
  three other objects (in a third of the scenes two of them touching), an arm entering
  from any side, a skin tone from dark to light and a sleeve of any colour (or none);
- the MuJoCo simulator (``likeme.world``, ``--sim N``): the simulated human
  (``likeme.world.human.Person``, random grasp, push, side, skin, sleeve) in the
  three-object scene, the Kinect moved to a pose drawn the same way, the chicken
  recoloured to a skin tone in a third of the scenes. The physics is real: the person's
  hand or arm sometimes shoves another object aside; an object that ends more than
  MOVE_THRESHOLD (5 cm) from where it started was pushed, and that is its true motion
  (``--verbose`` names such cases).

A demonstration's *motion* is right when the moved object is read with the demonstrated
motion and every other object as not moved; its *final state* is right when every object's
final state is the true one (objects matched by their start positions, within 6 cm; a
wrong number of objects is wrong on both counts). Columns: ``motion`` and ``final`` (every
reading counted, whether flagged or not), ``uncertain`` (how many demonstrations perception
flagged ``uncertain``: the imitation loop asks the person about them rather than acting),
``right|sure`` (motion and final state right, among the readings not flagged) and
``strict`` (motion and final right *and* not flagged, over all demonstrations: a flagged
reading counts as wrong).

    nice .venv/bin/python benchmarks/perception_accuracy.py [--n 240] [--sim 48] [--table-i 3]
        [--seed 0] [--verbose]
"""

from __future__ import annotations

import argparse
import os
import time
from collections import defaultdict

import numpy as np

from likeme.perception import Background, look_at, watch
from likeme.perception.corpus import camera_pose, score, synthetic_case
from likeme.perception.watch import MOVE_THRESHOLD

VERBOSE = False


def sim_cases(n: int, seed: int):
    """Seeded simulator demonstrations (see the module docstring)."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    import mujoco

    from likeme.world import Tabletop, layout
    from likeme.world.camera import Kinect
    from likeme.world.human import SKIN_DARK as SIM_DARK
    from likeme.world.human import SKIN_LIGHT as SIM_LIGHT
    from likeme.world.human import demonstrate, random_person

    scene = {"pear": ("pear", "left"), "lemon": ("lemon", "right"), "chicken": ("chicken", "right")}
    table = Tabletop()
    for k in range(n):
        rng = np.random.default_rng([seed, 7, k])
        states = {name: (kind, ("left", "right")[int(rng.integers(2))])
                  for name, (kind, _) in scene.items()}
        table.reset(states, seed=int(rng.integers(2**31)))
        model, data = table.model, table.data
        skin_kind = rng.uniform() < 1 / 3
        chicken = np.flatnonzero(model.geom_bodyid == model.body("chicken").id)
        tone = rng.uniform()
        rgb = [a + (b - a) * tone for a, b in zip(SIM_DARK, SIM_LIGHT, strict=True)]
        nominal = model.geom_rgba[chicken].copy()
        if skin_kind:
            model.geom_rgba[chicken] = (*rgb, 1.0)
        eye, target, pose = camera_pose(rng)
        cam = look_at(eye, target, up=(1, 0, 0) if np.hypot(*eye[:2]) < 1e-3 else
                      (-eye[0], -eye[1], 0.0))
        cid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, layout.CAMERA_NAME)
        home = model.cam_pos[cid].copy(), model.cam_quat[cid].copy()
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, (cam.camera_to_table[:3, :3] @ np.diag([1, -1, -1])).ravel())
        model.cam_pos[cid], model.cam_quat[cid] = eye, quat
        mujoco.mj_forward(model, data)   # the camera's pose in data follows the model's
        kinect = Kinect(model)
        background = kinect.render(data, rng=rng, hide_groups=(layout.GROUP_OBJECTS,
                                                               layout.GROUP_HAND))
        name = list(scene)[k % 3]
        motion = ("place", "push")[(k // 3) % 2]
        here = table.state(name)
        target = [s for s in ("left", "right", "off_table") if s != here][int(rng.integers(2))]
        person = random_person(rng)
        xy = {m: data.body(m).xpos[:2].copy() for m in scene}
        before = {m: table.state(m) for m in scene}
        frames = demonstrate(model, data, body=name, motion=motion, target=target,
                             kinect=kinect, rng=rng, person=person)
        nudged = {m for m in scene if m != name and
                  np.hypot(*(data.body(m).xpos[:2] - xy[m])) > MOVE_THRESHOLD}
        truth = [(xy[m], before[m], table.state(m),
                  motion if m == name else "push" if m in nudged else "none") for m in scene]
        if nudged and VERBOSE:
            print(f"  case #{k}: the person's hand or arm pushed {sorted(nudged)} too")
        style = person.grasp if motion == "place" else person.push
        kind = "skin-coloured" if skin_kind and name == "chicken" else name
        category = {"style": f"{motion}/{style}", "kind": kind, "camera": pose,
                    "others": "2 others", "touching": "apart"}
        yield kinect.camera, background, frames, truth, category
        kinect.close()
        model.cam_pos[cid], model.cam_quat[cid] = home
        model.geom_rgba[chicken] = nominal
    table.close()


def run(cases, label: str) -> dict:
    """Watch every case; print the per-category table (see the module docstring)."""
    per: dict = defaultdict(lambda: np.zeros(6, int))   # see COLUMNS
    frames_total, t0 = 0, time.process_time()
    for k, (camera, background, frames, truth, category) in enumerate(cases):
        result = watch(frames, camera=camera, background=Background.from_frames([background]))
        frames_total += len(frames)
        m, f = score(result, truth)
        unsure = result.uncertain
        if not (m and f) and VERBOSE:
            print(f"  wrong #{k}: {category} motion {'ok' if m else 'WRONG'} final "
                  f"{'ok' if f else 'WRONG'}: " + "; ".join(
                      f"{o.initial}->{o.final} {o.motion} {o.confidence:.2f}"
                      for o in result.objects), flush=True)
        for key in ("all", *[f"{k}: {v}" for k, v in category.items()]):
            per[key] += (1, m, f, unsure, (m and f) and not unsure, not unsure)
        n, m, f = per["all"][:3]
        if n % 24 == 0:
            print(f"  ... {n} done: motion {100 * m / n:.1f} %, final {100 * f / n:.1f} %",
                  flush=True)
    print(f"\n{label}: {per['all'][0]} demonstrations, {frames_total} frames "
          f"(perception + rendering {time.process_time() - t0:.0f} s CPU)")
    print(f"  {'category':<32}{'n':>5}{'motion':>9}{'final':>9}{'uncertain':>11}"
          f"{'right|sure':>12}{'strict':>9}")
    for key in sorted(per, key=lambda k: (k != "all", k)):
        n, m, f, u, ok_sure, sure = per[key]
        print(f"  {key:<32}{n:5d}{100 * m / n:8.1f}%{100 * f / n:8.1f}%{u:11d}"
              f"{100 * ok_sure / max(sure, 1):11.1f}%{100 * ok_sure / n:8.1f}%")
    return per


def table_i(rounds: int, seed: int) -> None:
    """The project's own simulated demonstrations, as Table I watches them
    (``likeme.loops.seen.watch_demonstration`` on the simulator: one object, the default human
    and Kinect): every kind x motion x interesting demonstration, ``rounds`` seeds each."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    from likeme.core import demonstrations
    from likeme.loops.seen import watch_demonstration
    from likeme.world import Tabletop

    robot = Tabletop()
    domain = robot.domain.domain
    right = total = 0
    t0 = time.process_time()
    for r in range(rounds):
        for kind in domain.kinds:
            for motion in robot.domain.motions:
                for initial, final in demonstrations(domain):
                    case_seed = int(np.random.default_rng([seed, r, total]).integers(2**31))
                    seen = watch_demonstration(robot, kind=kind, initial=initial, final=final,
                                               motion=motion, seed=case_seed)
                    ok = (seen.initial, seen.final, seen.motion) == (initial, final, motion)
                    right += ok
                    total += 1
                    if not ok and VERBOSE:
                        print(f"  wrong: {kind} {motion} {initial}->{final} read {seen}",
                              flush=True)
    robot.close()
    print(f"\nTable I demonstrations (simulator, default human): {right} of {total} read "
          f"right ({time.process_time() - t0:.0f} s CPU)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    parser.add_argument("--n", type=int, default=240, help="ray-cast demonstrations")
    parser.add_argument("--sim", type=int, default=0, help="simulator demonstrations")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--table-i", type=int, default=0, metavar="ROUNDS",
                        help="also watch the Table I demonstrations on the simulator, ROUNDS "
                             "seeds each (3: the 72 of docs/results.md)")
    parser.add_argument("--verbose", action="store_true", help="print every wrong reading")
    args = parser.parse_args()
    global VERBOSE
    VERBOSE = args.verbose
    if args.n:
        run((synthetic_case(args.seed * 100003 + i) for i in range(args.n)), "ray-caster")
    if args.sim:
        run(sim_cases(args.sim, args.seed), "MuJoCo simulator")
    if args.table_i:
        table_i(args.table_i, args.seed)


if __name__ == "__main__":
    main()
