"""The seeded corpus of ray-cast demonstrations that measures perception (one case per seed).

Each case draws, from its own seed: a camera pose around the table (height 1.35-1.8 m,
0-0.45 m off centre, tilted to look at the table; "overhead" when under 0.2 m off
centre, else "tilted"), the moved object's kind (lemon, pear, chicken or a skin-coloured
kind, by seed; each drawn as an ellipsoid of its bounding box and colour in the domain
file), the motion (the domain's lifted or slid one, by seed), the grasp or push style
(side, top with the palm over the object, fingertip pinch; flat hand or fingertips), one
to three other objects (two of them touching in about half the scenes with two or more), a target
in another state (off the table in a fifth of the scenes), an arm entering from any side,
a skin tone from dark to light and a sleeve of any colour (or none).
``likeme.perception.synthetic`` renders it; ``score`` says whether a watch read it right:
the motion when the moved object is read with the demonstrated motion and every other
object as not moved, the final state when every object's final state is the true one
(objects matched by their start positions, within MATCH; a wrong number of objects is
wrong on both counts). ``benchmarks/perception_accuracy.py`` runs it; the tests pin
single seeds of it.
"""

from __future__ import annotations

import math

import numpy as np

from likeme.perception.frames import look_at
from likeme.perception.synthetic import (
    GRASPS,
    PUSHES,
    Demonstrator,
    Ellipsoid,
    demonstration,
    render,
)
from likeme.spec import load_domain

__all__ = ["DRAWN", "SKIN_KIND", "MATCH", "kind_looks", "synthetic_case", "score",
           "camera_pose"]

#: The domain's kinds the seeds cycle through (``seed % 4`` picks the moved object's kind,
#: the fourth is SKIN_KIND), in the order that draws the scenes the tests pin; what each
#: looks like comes from the domain file (``kind_looks``).
DRAWN = ("lemon", "pear", "chicken")
#: A kind of the corpus's own, not the domain's: an object the colour of skin, which the
#: hand segmentation must keep apart from the hand. Semi-axes [m], RGB.
SKIN_KIND = "skin-coloured"
SKIN_KIND_LOOKS = ((0.045, 0.035, 0.032), (205, 140, 105))
SKIN_DARK, SKIN_LIGHT = (115, 64, 41), (225, 165, 130)
MATCH = 0.06  # [m] a read object is the true object that started this near


def _domain():
    """The paper's domain: the state classifier perception and the truth share (the
    shipped file, parsed once by ``load_domain``)."""
    return load_domain(None)


def kind_looks() -> dict[str, tuple[tuple[float, float, float], tuple[int, int, int]]]:
    """Each drawn kind's ellipsoid: semi-axes [m] (the half extents of the domain kind's
    bounding box) and RGB (its ``rgba``), and SKIN_KIND's."""
    kinds = _domain().kinds
    looks = {}
    for name in DRAWN:
        r, g, b = (round(255 * c) for c in kinds[name].rgba[:3])
        looks[name] = (kinds[name].half_extent, (r, g, b))
    return {**looks, SKIN_KIND: SKIN_KIND_LOOKS}


def camera_pose(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, str]:
    """A camera eye and target (table frame [m]) drawn around the table, and its label."""
    height = rng.uniform(1.35, 1.8)
    off = rng.uniform(0.0, 0.45)
    az = rng.uniform(-math.pi, math.pi)
    eye = np.array([off * math.cos(az), off * math.sin(az), height])
    target = np.array([*rng.uniform(-0.05, 0.05, 2), 0.0])
    return eye, target, "overhead" if off < 0.2 else "tilted"


def _camera(rng):
    eye, target, pose = camera_pose(rng)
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
    looks = kind_looks()
    kinds = list(looks)
    kind = kinds[seed % len(kinds)]
    lifted = (seed // len(kinds)) % 2 == 0
    motion = _domain().motion(lifted=lifted)   # the domain's name of that way of moving
    n_other = 1 + (seed // 8) % 3
    touching = n_other >= 2 and rng.uniform() < 0.5
    placed: list[tuple[np.ndarray, float]] = []
    shapes: list[Ellipsoid] = []
    for i, k in enumerate([kind] + [kinds[j] for j in rng.integers(0, 3, n_other)]):
        axes, rgb = looks[k]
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
    here = _domain().state_of(start)
    if rng.uniform() < 0.2:
        goal = start / np.linalg.norm(start) * 0.9   # off the table
    else:
        goal = _free_spot(rng, placed, placed[0][1] + 0.03)
        tries = 0
        while _domain().state_of(goal) == here and tries < 50:
            goal = _free_spot(rng, placed, placed[0][1] + 0.03)
            tries += 1
    tone = rng.uniform()
    sr, sg, sb = (int(a + (b - a) * tone) for a, b in zip(SKIN_DARK, SKIN_LIGHT, strict=True))
    skin = (sr, sg, sb)
    sleeve: tuple[int, int, int] | None = None
    if rng.uniform() >= 0.4:
        r, g, b = (int(v) for v in rng.integers(0, 256, 3))
        sleeve = (r, g, b)
    style = GRASPS[seed % 3] if lifted else PUSHES[seed % 2]
    person = Demonstrator(grasp=style if lifted else "side",
                          push="fingertips" if lifted else style,
                          arm_from=float(rng.uniform(-math.pi, math.pi)), skin=skin,
                          sleeve=sleeve)
    category = {"style": f"{motion}/{style}", "kind": kind, "camera": pose,
                "others": f"{n_other} other" + ("s" if n_other > 1 else ""),
                "touching": "touching" if touching else "apart"}
    if not frames:
        return category
    shots = demonstration(camera, shapes, mover=0, target=tuple(goal), lifted=lifted, rng=rng,
                          person=person)
    background = render(camera, rng=rng, noise_mm=2.0, dropout=0.01)
    truth = []
    for i, sh in enumerate(shapes):
        end = goal if i == 0 else np.asarray(sh.centre[:2])
        truth.append((np.asarray(sh.centre[:2]), _domain().state_of(sh.centre[:2]),
                      _domain().state_of(end), motion if i == 0 else "none"))
    return camera, background, shots, truth, category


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


