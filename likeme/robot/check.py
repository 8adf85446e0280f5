"""check_robot: does a robot conform to ``likeme.robot.Robot``, and do its camera, its
ground truth and its reports agree? (In the spirit of Gymnasium's ``check_env``.) It
raises :class:`ConformanceError` naming the first problem and returns a
:class:`Conformance` (what it ran) when there is none.

    from likeme.testing import check_robot
    check_robot(MyRobot(), trials=3)          # or: likeme check-robot mylab.robot:make

What it checks, in order: the protocol's members; the domain (a DomainSpec that survives
its JSON round trip); the camera (a valid calibration); then every kind x start state x
action, ``trials`` seeds each, every call through likeme's boundary
(``likeme.boundary``: a state outside the domain, a bad frame, an exception is the call
named); the ground-truth hook against the robot's own reports (the state it was reset
to, each Outcome's final state); the colours the camera sees against the kinds' ``rgba``
(frames sent as BGR); whether perception sees each kind at all; the camera's reading
against the ground truth, per kind and state (at most MAX_MISREAD of a state's readings
may differ: objects resting on a line between states); determinism (the same seed gives
the same frames and outcomes, bit for bit); and, for a Demonstrator, every motion from
every start state watched back as what was shown.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, NoReturn

from likeme.base.errors import CameraError, LikemeError
from likeme.perception import Background, Camera, Frame, watch
from likeme.robot.boundary import checked
from likeme.robot.protocol import Robot
from likeme.robot.sweep import OBJECT, read_state, run_sweep
from likeme.robot.verdicts import colour_problem, demonstration_problem, reading_problem
from likeme.spec import DomainSpec

__all__ = ["check_robot", "Conformance", "ConformanceError", "DEFAULT_TRIALS", "OBJECT"]

#: Seeds per kind x start state x action: 216 trials on the lab robot's domain (2 x 4 x 9),
#: 108 on the paper's (3 x 2 x 6) -- under a minute on 2 cores for the simulator.
DEFAULT_TRIALS = 3
_MEMBERS = ("domain", "camera", "reset", "act", "observe", "observe_background")
#: The motion perception gives a track it saw stay put.
STILL = "none"


class ConformanceError(LikemeError):
    """A robot does not conform to the Robot protocol; the message says how."""


@dataclass(frozen=True)
class Conformance:
    """What a passing check ran: ``trials`` actions (of ``kinds`` x ``starts`` x
    ``actions`` x ``seeds``, plus the determinism repeats), ``readings`` camera readings
    compared with the ground truth (``misread`` of them differed), ``hook`` whether the
    robot offers ``state(name)``, ``demonstrations`` watched back right, ``seconds`` [s]."""

    trials: int
    kinds: int
    starts: int
    actions: int
    seeds: int
    readings: int
    misread: int
    hook: bool
    demonstrations: int
    seconds: float


def _fail(problem: str) -> NoReturn:
    raise ConformanceError(f"check_robot: {problem}")


def check_robot(robot: Robot, *, trials: int = DEFAULT_TRIALS, seed: int = 0,
                actions: Sequence[str] | None = None, name: str | None = None) -> Conformance:
    """Raise ConformanceError naming the first way ``robot`` breaks the protocol.

    trials: seeds per kind x start state x action (``seed``, ``seed + 1``, ...).
    actions: the actions it tries (default: all the domain's). name: the robot's factory,
    as messages name it (default ``module:Class``).
    """
    began = time.perf_counter()
    if trials < 1:
        _fail(f"trials must be >= 1, got {trials!r}")
    for member in _MEMBERS:
        if not hasattr(robot, member):
            _fail(f"{type(robot).__name__} has no {member!r} (a Robot needs "
                  f"{', '.join(_MEMBERS)})")
    spec = _check_domain(robot.domain)
    _check_camera(robot.camera)
    dom = spec.domain
    actions = dom.actions if actions is None else tuple(actions)
    for action in actions:
        dom.index("action", action, where="check_robot actions")
    seeds = [seed + i for i in range(trials)]
    try:
        robot = checked(robot, name=name, hint=False)
        sweep = run_sweep(robot, kinds=dom.kinds, starts=dom.start_states, actions=actions,
                          seeds=seeds)
        for problem in (_lies(sweep), colour_problem(sweep, spec),
                        reading_problem(sweep, outside=spec.outside_state), _unseeded(sweep)):
            if problem:
                _fail(problem)
        demos = _demonstrations(robot, spec, seed)
    except ConformanceError:
        raise
    except LikemeError as exc:  # the boundary's RobotError, perception's FrameError
        raise ConformanceError(f"check_robot: {exc}") from None
    outside = spec.outside_state
    misread = sum(n for (_, truth), seen in sweep.readings.items()
                  for state, n in seen.items() if (outside if state is None else state) != truth)
    return Conformance(trials=sweep.trials, kinds=len(dom.kinds), starts=len(dom.start_states),
                       actions=len(actions), seeds=trials,
                       readings=sum(sum(c.values()) for c in sweep.readings.values()),
                       misread=misread, hook=sweep.hook_checks > 0, demonstrations=demos,
                       seconds=time.perf_counter() - began)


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


def _lies(sweep: Any) -> str | None:
    if not sweep.lies:
        return None
    reported, said, trial = sweep.lies[0]
    return (f"robot.state({OBJECT!r}) contradicts the robot's own reports in "
            f"{len(sweep.lies)} of {sweep.hook_checks} checks (first: {trial} the robot "
            f"reported {reported} but state() says {said}): the ground-truth hook must "
            "say where the object is")


def _unseeded(sweep: Any) -> str | None:
    if sweep.unseeded is None:
        return None
    return (f"{sweep.unseeded} twice gave different frames or outcomes: the robot is not "
            "deterministic under a seed (unseeded randomness: draw every random number "
            "from reset's seed)")


def _demonstrations(robot: Robot, spec: DomainSpec, seed: int) -> int:
    """Watch every motion from every start state (to the next start state, kinds in
    turn); the number watched back right, or the first one watched wrong as a failure."""
    demonstrate = getattr(robot, "demonstrate", None)   # (the optional Demonstrator)
    if not callable(demonstrate):
        return 0
    dom = spec.domain
    done = 0
    for m, motion in enumerate(spec.motions):
        for i, start in enumerate(dom.start_states):
            target = dom.start_states[(i + 1) % len(dom.start_states)]
            kind = dom.kinds[(m + i) % len(dom.kinds)]
            seen = _watch(robot, demonstrate, spec, kind=kind, start=start, target=target,
                          motion=motion, seed=seed + done)
            problem = demonstration_problem(seen, kind=kind, start=start, target=target,
                                            motion=motion)
            if problem:
                _fail(problem)
            done += 1
    return done


def _watch(robot: Robot, demonstrate: Callable[..., list[Frame]], spec: DomainSpec, *,
           kind: str, start: str, target: str, motion: str, seed: int) -> Watched:
    """What perception reads of one demonstration: the moved object's first state and
    motion from the frames, its final state from the robot's look at the table after."""
    robot.reset({OBJECT: (kind, start)}, seed=seed)
    background = Background.from_frames([robot.observe_background()])
    frames = demonstrate(OBJECT, motion=motion, target=target)
    tracks = sorted(watch(frames, camera=robot.camera, background=background,
                          domain=spec).objects, key=lambda t: t.motion == STILL)
    after = read_state(robot, robot.observe(), background) or spec.outside_state
    if not tracks:
        return Watched("nothing", str(after), "nothing", ("no object seen",))
    return Watched(tracks[0].initial, str(after), tracks[0].motion, tuple(tracks[0].doubts))


@dataclass(frozen=True)
class Watched:
    """A demonstration as perception read it: states, motion, doubts."""

    initial: str
    final: str
    motion: str
    doubts: tuple[str, ...] = ()
