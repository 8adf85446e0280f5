"""check_robot: does a robot conform to ``likeme.robot.Robot``? (In the spirit of
Gymnasium's ``check_env``.) It raises :class:`ConformanceError` naming the first problem
it finds and returns None when there is none.

    from likeme.testing import check_robot
    check_robot(MyRobot())

What it checks, in order: the protocol's members; the domain (a DomainSpec that survives
its JSON round trip); the camera (valid calibration); frames (RGB-D of the camera's size,
mostly valid depth); reset (the ground truth, when offered, says the state asked for, and
perception sees the object there); every action's Outcome (a state of the domain, a known
reason, times >= 0, the ground truth agrees); determinism (the same seed gives the same
frames and outcomes, bit for bit); and, for a Demonstrator, a demonstration's frames.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from likeme.base.errors import CameraError, FrameError, LikemeError
from likeme.perception import Background, Camera, Frame, detect, validate_frame
from likeme.robot import REASONS, Outcome, true_state
from likeme.spec import DomainSpec

__all__ = ["check_robot", "ConformanceError", "MIN_VALID_DEPTH", "OBJECT"]

#: The name check_robot gives the one object it puts on the table.
OBJECT = "object"
#: Fraction of a frame's pixels that must hold a depth reading (a Kinect gives > 0.9).
MIN_VALID_DEPTH = 0.5
_MEMBERS = ("domain", "camera", "reset", "act", "observe", "observe_background")


class ConformanceError(LikemeError):
    """A robot does not conform to the Robot protocol; the message says how."""


def _fail(problem: str) -> None:
    raise ConformanceError(f"check_robot: {problem}")


def check_robot(robot: Any, *, seed: int = 0, actions: Sequence[str] | None = None) -> None:
    """Raise ConformanceError naming the first way ``robot`` breaks the protocol.

    seed: the seed of every reset it makes. actions: the actions whose outcomes it
    checks (default: all the domain's).
    """
    for member in _MEMBERS:
        if not hasattr(robot, member):
            _fail(f"{type(robot).__name__} has no {member!r} (a Robot needs "
                  f"{', '.join(_MEMBERS)})")
    spec = _check_domain(robot.domain)
    camera = _check_camera(robot.camera)
    dom = spec.domain
    kind = dom.kinds[0]
    start = next((s for s in dom.start_states if spec.regions[s].reachable), dom.start_states[0])
    actions = dom.actions if actions is None else tuple(actions)
    for action in actions:
        dom.index("action", action, where="check_robot actions")
    first = _check_reset(robot, spec, camera, kind, start, seed)
    for action in actions:
        _check_act(robot, spec, kind, start, action, seed)
    again = _check_reset(robot, spec, camera, kind, start, seed)
    if not _same(first, again):
        _fail(f"reset(seed={seed}) twice gave different frames: not deterministic under a "
              "seed (draw every random number from the seed)")
    if actions:
        a, b = (_run(robot, kind, start, actions[0], seed) for _ in range(2))
        if a[0].final_state != b[0].final_state or not _same((a[1],), (b[1],)):
            _fail(f"act({actions[0]!r}) after reset(seed={seed}) twice gave different "
                  "outcomes or frames: not deterministic under a seed")
    if callable(getattr(robot, "demonstrate", None)):
        _check_demonstrate(robot, spec, camera, kind, start, seed)


def _check_domain(spec: Any) -> DomainSpec:
    if not isinstance(spec, DomainSpec):
        _fail(f"robot.domain must be a likeme.spec.DomainSpec, got {type(spec).__name__}")
    try:
        back = DomainSpec.from_dict(spec.to_dict(), where="robot.domain")
    except LikemeError as exc:
        _fail(f"robot.domain does not survive its JSON round trip: {exc}")
    if back.digest != spec.digest or back.domain != spec.domain:
        _fail("robot.domain changes in its JSON round trip (to_dict / from_dict)")
    return spec


def _check_camera(camera: Any) -> Camera:
    if not isinstance(camera, Camera):
        _fail(f"robot.camera must be a likeme.perception.Camera, got {type(camera).__name__}")
    try:
        Camera.from_json(camera.to_json(), where="robot.camera")
    except (CameraError, TypeError, ValueError) as exc:
        _fail(f"robot.camera is not a valid calibration: {exc}")
    return camera


def _frame(robot: Any, camera: Camera, what: str) -> Frame:
    try:
        frame = validate_frame(getattr(robot, what)(), camera, where=f"robot.{what}()")
    except FrameError as exc:
        _fail(str(exc))
    valid = float(np.count_nonzero(frame.depth)) / frame.depth.size
    if valid < MIN_VALID_DEPTH:
        _fail(f"robot.{what}(): only {valid:.0%} of the pixels have a depth reading (at least "
              f"{MIN_VALID_DEPTH:.0%} needed)")
    return frame


def _check_reset(robot: Any, spec: DomainSpec, camera: Camera, kind: str, state: str,
                 seed: int) -> tuple[Frame, Frame]:
    robot.reset({OBJECT: (kind, state)}, seed=seed)
    background = _frame(robot, camera, "observe_background")
    frame = _frame(robot, camera, "observe")
    truth = true_state(robot, OBJECT)
    if truth is not None and truth != state:
        _fail(f"after reset to {state!r}, robot.state({OBJECT!r}) says {truth!r}")
    seen = detect(frame, camera=camera, background=Background.from_frames([background]),
                  domain=spec)
    if not seen:
        _fail(f"after reset of a {kind} to {state!r}, perception sees no object in "
              "robot.observe() (is the object in view, and the background empty?)")
    found = max(seen, key=lambda d: d.area_px)
    if found.state != state:
        _fail(f"after reset of a {kind} to {state!r}, perception sees it {found.state!r} at "
              f"({found.centroid[0]:+.3f}, {found.centroid[1]:+.3f}) m: camera pose or "
              "regions disagree")
    return background, frame


def _run(robot: Any, kind: str, state: str, action: str, seed: int) -> tuple[Outcome, Frame]:
    robot.reset({OBJECT: (kind, state)}, seed=seed)
    outcome = robot.act(OBJECT, action)
    return outcome, robot.observe()


def _check_act(robot: Any, spec: DomainSpec, kind: str, state: str, action: str,
               seed: int) -> None:
    outcome, _ = _run(robot, kind, state, action, seed)
    where = f"act({OBJECT!r}, {action!r})"
    if not isinstance(outcome, Outcome):
        _fail(f"{where} must return a likeme.robot.Outcome, got {type(outcome).__name__}")
    if outcome.final_state not in spec.domain.states:
        _fail(f"{where}: final_state {outcome.final_state!r} is not a state of the domain "
              f"({', '.join(spec.domain.states)})")
    if not isinstance(outcome.completed, bool):
        _fail(f"{where}: completed must be a bool, got {outcome.completed!r}")
    if outcome.completed != (outcome.reason is None) or (
            outcome.reason is not None and outcome.reason not in REASONS):
        _fail(f"{where}: reason {outcome.reason!r} with completed={outcome.completed}; reason "
              f"is None when completed, else one of {', '.join(REASONS)}")
    for name in ("sim_seconds", "wall_seconds"):
        value = getattr(outcome, name)
        if not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
            _fail(f"{where}: {name} must be a finite number >= 0, got {value!r}")
    truth = true_state(robot, OBJECT)
    if truth is not None and truth != outcome.final_state:
        _fail(f"{where}: final_state {outcome.final_state!r} but robot.state({OBJECT!r}) "
              f"says {truth!r}")


def _check_demonstrate(robot: Any, spec: DomainSpec, camera: Camera, kind: str, start: str,
                       seed: int) -> None:
    target = next((s for s in spec.domain.states if s != start), start)
    motion = next(iter(spec.motions))
    robot.reset({OBJECT: (kind, start)}, seed=seed)
    frames = robot.demonstrate(OBJECT, motion=motion, target=target)
    if not isinstance(frames, list) or not frames:
        _fail(f"demonstrate({OBJECT!r}, motion={motion!r}, target={target!r}) must return a "
              "non-empty list of frames")
    for i, frame in enumerate(frames):
        try:
            validate_frame(frame, camera, where=f"demonstrate(...) frame {i}")
        except FrameError as exc:
            _fail(str(exc))
    truth = true_state(robot, OBJECT)
    if truth is not None and truth != target:
        _fail(f"after demonstrate(..., target={target!r}), robot.state({OBJECT!r}) says "
              f"{truth!r}")


def _same(a: Sequence[Frame], b: Sequence[Frame]) -> bool:
    return all(np.array_equal(x.color, y.color) and np.array_equal(x.depth, y.depth)
               for x, y in zip(a, b, strict=True))
