"""How often perception reads a demonstration right, over a seeded corpus of demonstrations.

Two renderers make the corpus, each demonstration drawn from its own seed:

- the procedural ray-caster (``likeme.perception.synthetic``, cheap): grasp style (side,
  top with the palm over the object, fingertip pinch; pushes with the flat hand or the
  fingertips) x kind (lemon, pear, chicken and a skin-coloured kind) x a camera pose drawn
  around the table (height 1.35-1.8 m, 0-0.45 m off centre, tilted to look at it) x one to
  three other objects (in a third of the scenes two of them touching), an arm entering
  from any side, a skin tone from dark to light and a sleeve of any colour (or none);
- the MuJoCo simulator (``likeme.world``, ``--sim N``): the simulated human
  (``likeme.world.human.Person``, random grasp, push, side, skin, sleeve) in the
  three-object scene, the Kinect moved to a pose drawn the same way, the chicken
  recoloured to a skin tone in a third of the scenes.

A demonstration's *motion* is right when the moved object is read with the demonstrated
motion and every other object as not moved; its *final state* is right when every object's
final state is the true one (objects matched by their start positions, within 6 cm; a
wrong number of objects is wrong on both counts). ``uncertain`` counts the demonstrations
perception flagged (they would be asked about, not acted on).

    nice .venv/bin/python benchmarks/perception_accuracy.py [--n 240] [--sim 48] [--seed 0]
"""

from __future__ import annotations

import argparse
import math
import os
import time
from collections import defaultdict

import numpy as np

from likeme.perception import Background, look_at, watch
from likeme.perception.synthetic import (
    GRASPS,
    PUSHES,
    Demonstrator,
    Ellipsoid,
    demonstration,
    render,
)
from likeme.spec import load_domain

KINDS = {  # semi-axes [m], RGB
    "lemon": ((0.043, 0.03, 0.03), (235, 220, 40)),
    "pear": ((0.048, 0.046, 0.06), (150, 190, 60)),
    "chicken": ((0.05, 0.03, 0.028), (237, 224, 199)),
    "skin-coloured": ((0.045, 0.035, 0.032), (205, 140, 105)),
}
SKIN_DARK, SKIN_LIGHT = (115, 64, 41), (225, 165, 130)
DOMAIN = load_domain(None)   # the paper's states: the classifier perception and truth share
MATCH = 0.06  # [m] a read object is the true object that started this near
VERBOSE = False


def _pose(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, str]:
    height = rng.uniform(1.35, 1.8)
    off = rng.uniform(0.0, 0.45)
    az = rng.uniform(-math.pi, math.pi)
    eye = np.array([off * math.cos(az), off * math.sin(az), height])
    target = np.array([*rng.uniform(-0.05, 0.05, 2), 0.0])
    return eye, target, "overhead" if off < 0.2 else "tilted"


def _camera(rng):
    eye, target, pose = _pose(rng)
    az = math.atan2(eye[1], eye[0]) if np.hypot(*eye[:2]) > 1e-3 else 0.0
    up = (-math.cos(az), -math.sin(az), 0.0)   # image up points away from the camera's side
    return look_at(eye, target, up=up, fx=480.0, fy=480.0, max_objects=4), pose


def _free_spot(rng, placed, radius, r_max=0.42):
    for _ in range(200):
        xy = rng.uniform(-r_max, r_max, 2)
        if np.hypot(*xy) < r_max and abs(xy[1]) > 0.06 and \
                all(np.hypot(*(xy - p)) > radius + q + 0.05 for p, q in placed):
            return xy
    raise RuntimeError("no free spot")


def synthetic_case(seed: int, *, frames: bool = True):
    """One seeded ray-cast demonstration: (camera, background, frames, truth, category);
    ``frames=False``: the category alone (nothing rendered)."""
    rng = np.random.default_rng(seed)
    camera, pose = _camera(rng)
    kinds = list(KINDS)
    kind = kinds[seed % len(kinds)]
    motion = ("place", "push")[(seed // len(kinds)) % 2]
    n_other = 1 + (seed // 8) % 3
    touching = n_other >= 2 and rng.uniform() < 0.5
    placed, shapes = [], []
    for i, k in enumerate([kind] + [kinds[j] for j in rng.integers(0, 3, n_other)]):
        axes, rgb = KINDS[k]
        if i == 2 and touching:   # against the previous one, along a random direction
            a = rng.uniform(0, 2 * math.pi)
            prev = placed[-1]
            xy = prev[0] + (prev[1] + max(axes[:2]) - 0.004) * np.array([math.cos(a), math.sin(a)])
            if np.hypot(*xy) > 0.45 or abs(xy[1]) < 0.05 or any(
                    np.hypot(*(xy - p)) < q + max(axes[:2]) for p, q in placed[:-1]):
                xy = _free_spot(rng, placed, max(axes[:2]))
                touching = False
        else:
            xy = _free_spot(rng, placed, max(axes[:2]) + (0.06 if i == 0 else 0.0))
        placed.append((xy, max(axes[:2])))
        shapes.append(Ellipsoid((float(xy[0]), float(xy[1]), axes[2]), axes, rgb,
                                yaw=float(rng.uniform(0, math.pi))))
    start = placed[0][0]
    here = DOMAIN.state_of(start)
    if rng.uniform() < 0.2:
        goal = start / np.linalg.norm(start) * 0.9   # off the table
    else:
        goal = _free_spot(rng, placed, placed[0][1] + 0.03)
        tries = 0
        while DOMAIN.state_of(goal) == here and tries < 50:
            goal = _free_spot(rng, placed, placed[0][1] + 0.03)
            tries += 1
    tone = rng.uniform()
    skin = tuple(int(a + (b - a) * tone) for a, b in zip(SKIN_DARK, SKIN_LIGHT, strict=True))
    sleeve = None if rng.uniform() < 0.4 else tuple(int(v) for v in rng.integers(0, 256, 3))
    style = GRASPS[seed % 3] if motion == "place" else PUSHES[seed % 2]
    person = Demonstrator(grasp=style if motion == "place" else "side",
                          push=style if motion == "push" else "fingertips",
                          arm_from=float(rng.uniform(-math.pi, math.pi)), skin=skin,
                          sleeve=sleeve)
    category = {"style": f"{motion}/{style}", "kind": kind, "camera": pose,
                "others": f"{n_other} other" + ("s" if n_other > 1 else ""),
                "touching": "touching" if touching else "apart"}
    if not frames:
        return category
    frames = demonstration(camera, shapes, mover=0, target=tuple(goal), motion=motion, rng=rng,
                           person=person)
    background = render(camera, rng=rng, noise_mm=2.0, dropout=0.01)
    truth = []
    for i, sh in enumerate(shapes):
        end = goal if i == 0 else np.asarray(sh.centre[:2])
        truth.append((np.asarray(sh.centre[:2]), DOMAIN.state_of(sh.centre[:2]),
                      DOMAIN.state_of(end), motion if i == 0 else "none"))
    return camera, background, frames, truth, category


def score(result, truth) -> tuple[bool, bool]:
    """(motion right, final states right) of one watched demonstration."""
    if len(result.objects) != len(truth):
        return False, False
    motion_ok = final_ok = True
    used = set()
    for xy, _initial, final, motion in truth:
        obj = min(result.objects, key=lambda o: math.dist(o.centroid_start, xy))
        if math.dist(obj.centroid_start, xy) > MATCH or obj.id in used:
            return False, False
        used.add(obj.id)
        motion_ok &= obj.motion == motion
        final_ok &= obj.final == final
    return motion_ok, final_ok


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
        eye, target, pose = _pose(rng)
        cam = look_at(eye, target, up=(1, 0, 0) if np.hypot(*eye[:2]) < 1e-3 else
                      (-eye[0], -eye[1], 0.0))
        cid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, layout.CAMERA_NAME)
        home = model.cam_pos[cid].copy(), model.cam_quat[cid].copy()
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, (cam.camera_to_table[:3, :3] @ np.diag([1, -1, -1])).ravel())
        model.cam_pos[cid], model.cam_quat[cid] = eye, quat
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
        truth = [(xy[m], before[m], table.state(m), motion if m == name else "none")
                 for m in scene]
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
    per: dict = defaultdict(lambda: [0, 0, 0, 0])   # n, motion ok, final ok, uncertain
    frames_total, t0 = 0, time.process_time()
    for camera, background, frames, truth, category in cases:
        result = watch(frames, camera=camera, background=Background.from_frames([background]))
        frames_total += len(frames)
        m, f = score(result, truth)
        if not (m and f) and VERBOSE:
            print(f"  wrong: {category} motion {'ok' if m else 'WRONG'} final "
                  f"{'ok' if f else 'WRONG'}: " + "; ".join(
                      f"{o.initial}->{o.final} {o.motion} {o.confidence:.2f}"
                      for o in result.objects), flush=True)
        for key in ("all", *[f"{k}: {v}" for k, v in category.items()]):
            row = per[key]
            row[0] += 1
            row[1] += m
            row[2] += f
            row[3] += result.uncertain
        n, m, f, _ = per["all"]
        if n % 24 == 0:
            print(f"  ... {n} done: motion {100 * m / n:.1f} %, final {100 * f / n:.1f} %",
                  flush=True)
    print(f"\n{label}: {per['all'][0]} demonstrations, {frames_total} frames "
          f"(perception + rendering {time.process_time() - t0:.0f} s CPU)")
    print(f"  {'category':<34}{'n':>5}{'motion':>9}{'final':>9}{'uncertain':>11}")
    for key in sorted(per, key=lambda k: (k != "all", k)):
        n, m, f, u = per[key]
        print(f"  {key:<34}{n:5d}{100 * m / n:8.1f}%{100 * f / n:8.1f}%{u:11d}")
    return per


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    parser.add_argument("--n", type=int, default=240, help="ray-cast demonstrations")
    parser.add_argument("--sim", type=int, default=0, help="simulator demonstrations")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--verbose", action="store_true", help="print every wrong reading")
    args = parser.parse_args()
    global VERBOSE
    VERBOSE = args.verbose
    run((synthetic_case(args.seed * 100003 + i) for i in range(args.n)), "ray-caster")
    if args.sim:
        run(sim_cases(args.sim, args.seed), "MuJoCo simulator")


if __name__ == "__main__":
    main()
