"""The robot's skills of paper III-D, ``place`` and ``push``, aimed at a domain's states.

Every action of the domain file is a skill (``SKILLS``) with a target state and
parameters (``likeme.spec.ActionSpec``); where a skill aims, whether the object can be
reached and what state it ends in all come from the domain's regions (``likeme.spec``).

Skills see the object as perception would: its centroid and rotated-box major axis with
seeded Gaussian noise (``SIGMA_XY``, ``SIGMA_YAW``), and its top from depth
(``SIGMA_TOP``). Physics then decides what happens. A skill returns ``None`` when its
motion completed, else the reason of ``likeme.robot.FAILURES``; the caller reads the final
state from the simulation (``state_of``).

- place: above the centroid, gripper closing across the major axis, descend to
  ``GRASP_DEPTH`` below the top, close, lift. Not up → ``not_lifted``; lost on the way →
  ``dropped``; else carry to the target region's centre (for a region outside the
  table: over its landing spot, the off-table shelf) and release. A target beyond the
  arm's reach on the way (``ik_failed``): it lets go of the object where it is.
- push: gripper closed, started behind the object on the line from it to the target
  (straight across a half-plane's or band's boundary, ``Region.aim``; to the region's
  centre if already there; straight out over the edge along the object's region's
  outward direction for an outside target), pushed until the state changes (params
  ``stop_on_change``, default true, + ``overshoot`` [m], default ``PUSH_EXTRA``), or the
  target is reached, or IK fails (``ik_failed``: beyond reach or joint limits). Into an
  on-table region the front finger's rounded knuckle pushes; off the table the gripper
  is turned parallel to the boundary (paper III-D) and pushes with the fingers' side.
- Objects in a region that is not ``reachable`` (the paper's off-table) are outside the
  arm's workspace: ``ik_failed`` (paper footnote 1).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from likeme.base.errors import DomainError
from likeme.robot import Failure
from likeme.spec import ActionSpec, DomainSpec
from likeme.world.motion import Driver, IKFailed

__all__ = ["SKILLS", "SKILL_PARAMS", "state_of", "SIGMA_XY", "SIGMA_YAW", "SIGMA_TOP",
           "perceive", "PUSH_PARAMS", "MAX_OVERSHOOT", "param_problem", "PLACE_AT", "PUSH_ALONG",
           "Skill", "skill_of"]

SIGMA_XY = 0.010    # [m] perceived centroid noise, per axis
SIGMA_YAW = 0.10    # [rad] perceived major-axis noise
SIGMA_TOP = 0.006   # [m] perceived top-height noise (Kinect depth at ~1.7 m)
GRASP_DEPTH = 0.030  # [m] fingertips this far below the perceived top
HOVER = 0.09        # [m] approach height above the object's top
CARRY_Z = 0.22      # [m] grip height while carrying
PUSH_Z = 0.015      # [m] fingertip height while pushing
PUSH_GAP = 0.025    # [m] start this far behind the object's back
PUSH_EXTRA = 0.03   # [m] keep pushing this far after the state changed
SPEED = 0.25        # [m/s] Cartesian speed (descend, lift, push)
CARRY_SPEED = 0.45  # [m/s]
BELOW_TABLE = -0.02  # [m] a centre of mass lower than this has fallen off the table
LATERAL_LIMIT = 0.35  # [m] a push across a boundary stays within this of the table's axis
OFF_EDGE = 0.12     # [m] a push off the table aims this far beyond the edge
PUSH_PARAMS = ("stop_on_change", "overshoot")
#: The parameterised forms (an action without a target, ``likeme.continuous``): a place
#: *at* a point and a push *along* a heading [rad] *for* a distance [m].
PLACE_AT = ("x", "y")
PUSH_ALONG = ("heading", "distance")
MAX_OVERSHOOT = 1.0  # [m] a push's overshoot beyond the state change: more leaves any table


def param_problem(key: str, value: object) -> str | None:
    """What is wrong with the value of push parameter ``key`` (None: nothing):
    ``stop_on_change`` is a boolean (a string "false" is not), ``overshoot`` a finite
    number of metres in 0..MAX_OVERSHOOT."""
    if key == "stop_on_change" and not isinstance(value, bool):
        return f"must be true or false, got {value!r}"
    if key == "overshoot" and (isinstance(value, bool) or not isinstance(value, int | float)
                               or not 0 <= value <= MAX_OVERSHOOT):  # NaN fails this too
        return f"must be a number of metres in 0..{MAX_OVERSHOOT:g}, got {value!r}"
    return None


def state_of(data, body: int, domain: DomainSpec) -> str:
    """The discrete state of ``body`` from its true pose: the domain's classifier of its
    centre of mass, or the outside state once it fell below the table top."""
    x, y, z = data.xipos[body]
    outside = domain.outside_state
    if z < BELOW_TABLE and outside is not None:   # (no outside region: the state below it)
        return outside
    return domain.state_of((x, y))


def _corners(model, data, body: int) -> np.ndarray:
    """World corners of the bounding boxes of the body's geoms: (8 * n_geoms, 3) [m]."""
    out = []
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    for g in np.flatnonzero(model.geom_bodyid == body):
        centre, half = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
        local = centre + signs * half
        out.append(data.geom_xpos[g] + local @ data.geom_xmat[g].reshape(3, 3).T)
    return np.concatenate(out)


def perceive(model, data, body: int, rng: np.random.Generator) -> tuple[np.ndarray, float, float]:
    """Perceived (centroid (2,) [m], major-axis yaw [rad], top height [m])."""
    corners = _corners(model, data, body)
    xmat = data.xmat[body].reshape(3, 3)
    centre = data.xpos[body][:2] + rng.normal(0.0, SIGMA_XY, 2)
    yaw = float(np.arctan2(xmat[1, 0], xmat[0, 0]) + rng.normal(0.0, SIGMA_YAW))
    top = float(corners[:, 2].max() + rng.normal(0.0, SIGMA_TOP))
    return centre, yaw, top


def _wrist_yaw(drv: Driver, yaw: float, point: np.ndarray) -> float:
    """``yaw`` modulo pi, nearest to the direction the base faces when reaching ``point``."""
    bx, by = drv.arm.base
    facing = np.arctan2(point[1] - by, point[0] - bx)
    return float(facing + (yaw - facing + np.pi / 2) % np.pi - np.pi / 2)


def _reachable(drv: Driver, domain: DomainSpec, centre: np.ndarray) -> bool:
    """The object's region is in the workspace, and the arm reaches its centroid."""
    return domain.regions[domain.state_of(centre)].reachable and drv.arm.reachable(centre)


def _home(drv: Driver) -> None:
    drv.move_joints(drv.arm.home_q, 1.0)


def place(drv: Driver, body: int, action: ActionSpec, domain: DomainSpec,
          rng: np.random.Generator) -> Failure | None:
    model, data = drv.model, drv.data
    region = None if action.target is None else domain.regions[action.target]
    centre, major, top = perceive(model, data, body, rng)
    if not _reachable(drv, domain, centre):
        return "ik_failed"
    yaw = _wrist_yaw(drv, major + np.pi / 2, centre)
    grasp_z = max(top - GRASP_DEPTH, 0.012)
    try:
        drv.gripper(drv.arm.max_opening)
        drv.move_joints(drv.solve(np.array([*centre, top + HOVER]), yaw), 1.2)
        drv.move_line(np.array([*centre, grasp_z]), yaw, SPEED)
        drv.wait(0.2)
        drv.gripper(0.0)
        drv.wait(0.4)
        z0 = float(data.xipos[body][2])
        drv.move_line(np.array([*centre, CARRY_Z]), yaw, SPEED)
        drv.wait(0.1)
        if data.xipos[body][2] - z0 < 0.05 or not _held(drv, body):
            drv.gripper(drv.arm.max_opening)
            drv.wait(0.2)
            return _retreat(drv, "not_lifted")
        goal = np.asarray(region.centre if region is not None else
                          [action.params[p] for p in PLACE_AT], dtype=float)
        lost = drv.move_line(np.array([*goal, CARRY_Z]), yaw, CARRY_SPEED,
                             stop=lambda: not _held(drv, body))
        if lost:
            return _retreat(drv, "dropped")
        if region.on_table if region is not None else domain.geometry.contains(goal):
            bottom = _corners(model, data, body)[:, 2].min()
            grip_z = drv.grip_position()[2]
            drv.move_line(np.array([*goal, max(grip_z - bottom + 0.01, PUSH_Z)]), yaw, SPEED)
        drv.gripper(drv.arm.max_opening)
        drv.wait(0.3)
        return _retreat(drv, None)
    except IKFailed:  # beyond reach on the way: let go of what it holds, where it is
        if _held(drv, body):
            drv.gripper(drv.arm.max_opening)
            drv.wait(0.3)
        return _retreat(drv, "ik_failed")


def _held(drv: Driver, body: int) -> bool:
    return bool(np.linalg.norm(drv.data.xipos[body] - drv.grip_position()) < 0.08)


def _retreat(drv: Driver, reason: Failure | None) -> Failure | None:
    """Lift straight up (if possible) and go home."""
    up = drv.ik.grip_position(drv.q_ref) + np.array([0.0, 0.0, 0.08])
    try:
        yaw = _current_yaw(drv)
        drv.move_line(up, yaw, SPEED)
    except IKFailed:
        pass
    _home(drv)
    return reason


def _current_yaw(drv: Driver) -> float:
    return drv.ik.grip_yaw()


def push(drv: Driver, body: int, action: ActionSpec, domain: DomainSpec,
         rng: np.random.Generator) -> Failure | None:
    model, data = drv.model, drv.data
    centre, _, _ = perceive(model, data, body, rng)
    if not _reachable(drv, domain, centre):
        return "ik_failed"
    if action.target is None:   # along a heading for a distance
        h, dist = (float(action.params[p]) for p in PUSH_ALONG)
        return _push_to(drv, body, domain, centre, centre + dist * np.array(
            [np.cos(h), np.sin(h)]), on_table=True, stop=False, extra=0.0)
    region = domain.regions[action.target]
    start_state = state_of(data, body, domain)
    if not region.on_table:  # straight out over the edge
        d = domain.regions[domain.state_of(centre)].outward(centre)
        goal = centre - (centre @ d) * d + d * (domain.geometry.support(d) + OFF_EDGE)
    elif action.target == start_state:
        goal = np.asarray(region.centre, dtype=float)
    else:  # across the boundary, perpendicular to it (paper III-D)
        goal = region.aim(centre, lateral_limit=LATERAL_LIMIT)
    stop = action.target != start_state and bool(action.param("stop_on_change", True))
    extra = float(action.param("overshoot", PUSH_EXTRA))
    return _push_to(drv, body, domain, centre, goal, on_table=region.on_table, stop=stop,
                    extra=extra)


def _push_to(drv: Driver, body: int, domain: DomainSpec, centre: np.ndarray,
             goal: np.ndarray, *, on_table: bool, stop: bool, extra: float) -> Failure | None:
    """Push the object at ``centre`` toward ``goal``; ``stop``: once its state changed
    (then ``extra`` [m] further)."""
    model, data = drv.model, drv.data
    start_state = state_of(data, body, domain)
    delta = goal - centre
    if np.linalg.norm(delta) < 0.03:
        return None
    d = delta / np.linalg.norm(delta)
    corners = _corners(model, data, body)[:, :2]
    reach_back = float(np.max((corners - centre) @ -d))
    # how far the pusher's front is ahead of the grip site [m] (the arm's declaration)
    front = drv.arm.push_front if on_table else drv.arm.push_side
    start = centre - d * (reach_back + front + PUSH_GAP)
    end = goal - d * 0.01
    # Pads face the push into an on-table region; turned parallel to the boundary for off
    # the table (paper III-D), which pushes with the fingers' narrow side.
    turn = 0.0 if on_table else np.pi / 2
    yaw = _wrist_yaw(drv, float(np.arctan2(d[1], d[0])) + turn, start)

    def changed() -> bool:
        return state_of(data, body, domain) != start_state

    try:
        drv.gripper(0.0)
        drv.move_joints(drv.solve(np.array([*start, 0.12]), yaw), 1.2)
        drv.move_line(np.array([*start, PUSH_Z]), yaw, SPEED)
        if drv.move_line(np.array([*end, PUSH_Z]), yaw, SPEED,
                         stop=changed if stop else None):
            here = drv.ik.grip_position(drv.q_ref)
            try:
                drv.move_line(np.array([*(here[:2] + d * extra), PUSH_Z]), yaw, SPEED)
            except IKFailed:
                pass
        return _retreat(drv, None)
    except IKFailed:
        return _retreat(drv, "ik_failed")


#: A skill: (driver, object body, action, domain, rng) -> None (completed) or why not.
Skill = Callable[[Driver, int, ActionSpec, DomainSpec, np.random.Generator], Failure | None]
SKILLS: dict[str, Skill] = {"place": place, "push": push}
#: The parameters each skill reads from its action's ``params``.
SKILL_PARAMS: dict[str, tuple[str, ...]] = {"place": (), "push": PUSH_PARAMS}


def skill_of(action: ActionSpec) -> Skill:
    """The skill ``action`` names (``likeme.world.simulable.check_domain`` refuses a domain
    with any other, so a DomainError here is a caller's slip)."""
    if action.skill is None or action.skill not in SKILLS:
        raise DomainError(f"action skill {action.skill!r}: the simulator has no such skill; "
                          f"valid: {', '.join(SKILLS)}")
    return SKILLS[action.skill]
