"""The simulated human demonstrator: a skin-coloured hand and a long forearm on a mocap body.

The human always succeeds (paper IV), so its motion is scripted and kinematic: while the
hand holds (a lifted motion) or pushes (a slid one) the object, the object's free joint
follows the hand (qpos and qvel set every physics step); after release physics takes over
and lets it settle (or fall, when it went over the edge). The hand's geoms do not collide;
how the person looks and holds its hand is ``likeme.world.person``'s. A lifted motion
grasps the object from the human's side (+x, opposite the robot) so it stays visible from
above, lifts it ``LIFT`` clear of the table, carries it and puts it down; a slid one slides
it along the table to the target (over the edge for a state beyond it) without lifting it.
Which a motion is, the domain's ``[motions]`` say (``lifted``).
Targets come from the domain (``likeme.spec``, default the paper's): the target region's
centre plus up to ``TARGET_JITTER`` from ``rng``; for the region outside the table,
towards its centre (the shelf; radially outwards if that lies on the table); if that path
passes within ``CLEARANCE`` of another object, other seeded points of the target region
are tried, so the human does not knock the other objects about.
"""

from __future__ import annotations

import mujoco
import numpy as np

from likeme.base.errors import UnknownNameError, WorldError
from likeme.perception.frames import Frame
from likeme.spec import Disc, DomainSpec, Table, load_domain
from likeme.world import layout
from likeme.world._human_path import Segment, plan_place, plan_push, play, to_circle
from likeme.world.camera import Kinect
from likeme.world.person import (
    GRASPS,
    PUSHES,
    SKIN_DARK,
    SKIN_LIGHT,
    SKIN_RGBA,
    Person,
    dress,
    hand_mjcf,
    random_person,
)

__all__ = ["hand_mjcf", "demonstrate", "Person", "random_person", "dress", "GRASPS", "PUSHES",
           "SKIN_RGBA", "SKIN_DARK", "SKIN_LIGHT", "LIFT", "TARGET_JITTER", "CLEARANCE",
           "ARM_CLEARANCE"]

LIFT = 0.12             # [m] how far a lifted motion raises the object's bottom
TARGET_JITTER = 0.04    # [m] uniform jitter of the put-down point around the region centre
CLEARANCE = 0.14        # [m] the object's path keeps this far from other objects' centres
ARM_CLEARANCE = 0.3     # [m] ... and this far from the arm's base (``arm_base``)
_N_CANDIDATES = 24      # seeded candidate end points tried in turn
_MAX_SECONDS = 3.8      # [s] a demonstration is squeezed to at most this much simulated time


def demonstrate(model: mujoco.MjModel, data: mujoco.MjData, *, body: str | int, motion: str,
                target: str, kinect: Kinect, rng: np.random.Generator, fps: float = 15.0,
                trace: list | None = None, domain: DomainSpec | None = None,
                person: Person | None = None,
                arm_base: tuple[float, float] | None = layout.ARM_BASE,
                point: tuple[float, float] | None = None) -> list[Frame]:
    """Move object ``body`` to state ``target`` by ``motion`` and return the frames seen;
    ``point`` (x, y) [m]: to that point of the table (in ``target``), not a seeded one.

    kinect: a ``likeme.world.camera.Kinect`` on ``model``; frames at ``fps`` of simulated
    time, the first before the hand enters, the last after it left (<= 3.8 s, <= 58
    frames). ``motion``: a motion of ``domain`` (None: the paper's), lifted or slid as its
    ``[motions]`` say; ``target``: a state of it.
    trace: if given, gets one ``(time [s], (x, y, z) [m] of the object's bottom centre)``
    per frame, for checking lift height. person: how the person moves and looks
    (default ``Person()``: a bare-armed side grasp from the human's side, +x).
    arm_base: (x, y) [m] of the base of the arm in the scene, which the object's path
    keeps ``ARM_CLEARANCE`` from (default: the default arm's; None: no arm). Advances
    ``data`` (physics) as it goes.
    """
    person = Person() if person is None else person
    domain = load_domain(None) if domain is None else domain
    if motion not in domain.motions:
        raise UnknownNameError("motion", motion, tuple(domain.motions), where="demonstrate")
    lifted = domain.motions[motion].lifted
    if target not in domain.regions:
        raise UnknownNameError("target", target, tuple(domain.regions), where="demonstrate")
    if not fps > 0:
        raise WorldError(f"demonstrate: fps must be > 0, got {fps!r}")
    bid = _body_id(model, body)
    hand_mocap = _hand_mocap(model)
    joint = _free_joint(model, bid)
    mujoco.mj_forward(model, data)
    xyz = data.xpos[bid]
    if not lifted and (xyz[2] < -0.05 or not domain.geometry.contains(xyz[:2])):
        raise WorldError(f"demonstrate: {model.body(bid).name!r} is off the table; a slid "
                         f"motion ({motion!r}) cannot slide it back up onto the table (use "
                         f"a lifted one: motion={domain.motion(lifted=True)!r})")
    goal = (_goal_xy(model, data, bid, target, lifted, rng, domain, arm_base) if point is None
            else np.asarray(point, dtype=float))
    style = person.grasp if lifted else person.push
    dress(model, person, style="top" if style == "top" else "side")
    if lifted:
        segments = plan_place(model, data, bid, goal, lift=LIFT, grasp=person.grasp,
                              side=person.side, table_radius=domain.geometry.radius)
    else:
        segments = plan_push(model, data, bid, goal,
                             off_table=not domain.regions[target].on_table,
                             low=person.push == "fingertips", table_radius=domain.geometry.radius)
    segments = _squeeze(segments, _MAX_SECONDS)
    return play(model, data, segments, bid=bid, joint=joint, mocap=hand_mocap,
                kinect=kinect, rng=rng, fps=fps, trace=trace)


def _goal_xy(model: mujoco.MjModel, data: mujoco.MjData, bid: int, target: str,
             lifted: bool, rng: np.random.Generator, domain: DomainSpec,
             arm_base: tuple[float, float] | None) -> np.ndarray:
    """Where the object's centre should end (x, y) [m]: the first of a few seeded candidate
    points in the target area whose path keeps ``CLEARANCE`` from every other object and
    ``ARM_CLEARANCE`` from the arm's base (as a person puts a thing down in a free spot),
    else the candidate with the most room."""
    start = data.xpos[bid, :2].copy()
    obstacles = [(p, CLEARANCE) for p in _other_objects(model, data, bid)]
    if arm_base is not None:
        obstacles.append((np.asarray(arm_base, dtype=float), ARM_CLEARANCE))
    best: np.ndarray | None = None
    room = -np.inf
    outside = not domain.regions[target].on_table
    for goal in _candidates(start, target, lifted, rng, domain):
        path_end = goal
        if outside and not lifted:   # the object falls at the edge
            line = (goal - start) / max(np.linalg.norm(goal - start), 1e-9)
            path_end = start + line * (_to_edge(domain.geometry, start, line) + 0.05)
        gap = min((_distance_to_segment(p, start, path_end) - need for p, need in obstacles),
                  default=np.inf)
        if gap >= 0.0:
            return goal
        if gap > room:
            best, room = goal, gap
    if best is None:   # (the nominal point is always a candidate: only a NaN room gets here)
        raise WorldError(f"demonstrate: no end point for the object in {target!r}")
    return best


def _to_edge(table: Table, xy: np.ndarray, direction: np.ndarray) -> float:
    """Distance [m] from ``xy`` along unit ``direction`` to the table's edge."""
    outline = table.outline
    if isinstance(outline, Disc) and outline.centre == (0.0, 0.0):
        return to_circle(xy, direction, outline.radius)
    ts = np.arange(0.0, 2 * table.radius + 1.0, 0.002)
    off = ~np.asarray(table.contains(xy + ts[:, None] * direction))
    return float(ts[np.argmax(off)]) if off.any() else float(ts[-1])


def _candidates(start: np.ndarray, target: str, lifted: bool, rng: np.random.Generator,
                domain: DomainSpec):
    """Candidate end points: the nominal one (jittered by TARGET_JITTER), then wider
    points of the target region; a push off the table tries directions around the
    nearest edge's."""
    region, table = domain.regions[target], domain.geometry
    centre = np.asarray(region.centre, dtype=float)
    has_shelf = table.edge_distance(centre) < -0.05
    radial = np.arctan2(start[1], start[0]) if np.hypot(*start) > 1e-3 else np.pi / 2
    if not region.on_table and (not lifted or not has_shelf):
        first = centre if has_shelf else start + np.array([np.cos(radial), np.sin(radial)])
        yield first + rng.uniform(-TARGET_JITTER, TARGET_JITTER, size=2)
        for _ in range(_N_CANDIDATES - 1):
            angle = radial + rng.uniform(-1.2, 1.2)
            yield start + np.array([np.cos(angle), np.sin(angle)])
        return
    spread = np.array([0.08, 0.07]) if not region.on_table else (0.15, 0.1)
    yield centre + rng.uniform(-TARGET_JITTER, TARGET_JITTER, size=2)
    for _ in range(_N_CANDIDATES - 1):
        goal = centre + rng.uniform(-1.0, 1.0, size=2) * spread
        if not region.on_table or (table.edge_distance(goal) > 0.12
                                   and domain.state_of(goal) == target):
            yield goal


def _other_objects(model: mujoco.MjModel, data: mujoco.MjData, bid: int) -> list[np.ndarray]:
    """(x, y) of the other free bodies that are in play (above the floor)."""
    out = []
    for j in np.flatnonzero(model.jnt_type == mujoco.mjtJoint.mjJNT_FREE):
        other = model.jnt_bodyid[j]
        if other != bid and data.xpos[other, 2] > layout.FLOOR_Z + 0.1:
            out.append(data.xpos[other, :2].copy())
    return out


def _distance_to_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = np.clip((p - a) @ ab / max(ab @ ab, 1e-12), 0.0, 1.0)
    return float(np.linalg.norm(p - (a + t * ab)))


def _squeeze(segments: list[Segment], limit: float) -> list[Segment]:
    total = sum(s.duration for s in segments)
    if total <= limit:
        return segments
    return [s._replace(duration=s.duration * limit / total) for s in segments]


def _body_id(model: mujoco.MjModel, body: str | int) -> int:
    if isinstance(body, str):
        bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body)
        if bid < 0:
            names = [model.body(i).name for i in range(model.nbody)]
            raise UnknownNameError("body", body, names, where="demonstrate")
        return bid
    if not 0 < int(body) < model.nbody:
        raise WorldError(f"demonstrate: body id {body} not in 1..{model.nbody - 1}")
    return int(body)


def _hand_mocap(model: mujoco.MjModel) -> int:
    bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, layout.HAND_BODY)
    if bid < 0 or model.body_mocapid[bid] < 0:
        raise WorldError(f"demonstrate: the model has no mocap body {layout.HAND_BODY!r} "
                         "(insert likeme.world.human.hand_mjcf() into <worldbody>)")
    return int(model.body_mocapid[bid])


def _free_joint(model: mujoco.MjModel, bid: int) -> int:
    start, count = model.body_jntadr[bid], model.body_jntnum[bid]
    for j in range(start, start + count):
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            return int(j)
    raise WorldError(f"demonstrate: body {model.body(bid).name!r} has no free joint; "
                     "the human moves free objects only")
