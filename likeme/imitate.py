"""Goal-based imitation in the loop (Algorithm 2 on a robot): the human demonstrates,
the robot watches through its camera, infers the goal, decides, and then either acts
(and checks the result with its own eyes) or asks the human, who then does it.

    from likeme.imitate import imitate
    episode = imitate(model, Tabletop(), kind="pear", initial="left", final="right",
                      motion="place", tau=0.5, seed=0)
    episode.decision.action, episode.performer, episode.success
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from likeme.core import Decision, Model, decide
from likeme.explore import OBJECT, perceive_state, start_scene, trial_seed
from likeme.perception import watch
from likeme.robot import Outcome

__all__ = ["Seen", "Episode", "watch_demonstration", "human_helps", "true_state", "imitate"]


@dataclass(frozen=True)
class Seen:
    """What the robot saw in a demonstration: the moved object's initial and final
    states and motion (``place`` lifted, ``push`` slid, ``none`` nothing moved), and how
    many frames perception used / skipped as unusable."""

    initial: str
    final: str
    motion: str
    frames_used: int
    frames_skipped: int


def watch_demonstration(robot: Any, *, kind: str, initial: str, final: str, motion: str,
                        seed: int) -> Seen:
    """Set up one object of ``kind`` in ``initial``; the human moves it to ``final`` by
    ``motion``; the robot watches the frames. ``robot`` is a Robot and a Demonstrator.

    The final state is what the robot sees when it looks at the table after the human
    has gone (as it does after its own actions): an object that fell out of view during
    the demonstration, which the frames alone leave where it was last seen, is then
    ``off_table``."""
    background = start_scene(robot, kind, initial, seed=seed)
    frames = robot.demonstrate(OBJECT, motion=motion, target=final)
    seen = watch(frames, camera=robot.camera, background=background)
    after = perceive_state(robot, background)
    tracks = sorted(seen.objects, key=lambda t: t.motion == "none")  # moved objects first
    if not tracks:
        return Seen("off_table", after, "none", seen.frames_used, seen.frames_skipped)
    track = tracks[0]
    return Seen(track.initial, after, track.motion, seen.frames_used, seen.frames_skipped)


def true_state(robot: Any, name: str = OBJECT) -> str | None:
    """The robot's ground truth for an object, when it offers one (``robot.state(name)``,
    as the simulator does); None otherwise."""
    state = getattr(robot, "state", None)
    return state(name) if callable(state) else None


def human_helps(robot: Any, *, kind: str, start: str, target: str, motion: str,
                seed: int) -> tuple[str, str | None]:
    """Asked for help, the human moves the object from ``start`` to ``target``; the
    state the robot then sees, and the ground truth (None if the robot has none)."""
    background = start_scene(robot, kind, start, seed=seed)
    if target != start:  # already there: nothing for the human to do
        robot.demonstrate(OBJECT, motion="place" if start == "off_table" else motion,
                          target=target)
    return perceive_state(robot, background), true_state(robot)


@dataclass(frozen=True)
class Episode:
    """One demonstration imitated.

    demonstrated: what the human was told to do (initial, final, motion); seen: what the
    robot perceived; current / decision: the robot's object's perceived start state and
    Algorithm 2's decision; performer: ``robot`` (it acted) or ``human`` (it asked);
    outcome: the robot's action outcome (None when the human did it); result: the final
    state the robot saw (result_true: the ground truth, None if unknown); target: the
    inferred goal's target state; success: result == target
    (the goal the robot inferred) and target == the demonstrated final state.
    """

    kind: str
    demonstrated: dict[str, str]
    seen: Seen
    current: str
    decision: Decision
    performer: str
    outcome: Outcome | None
    result: str
    result_true: str | None
    target: str
    success: bool

    def to_dict(self) -> dict[str, Any]:
        return {"kind": self.kind, "demonstrated": dict(self.demonstrated),
                "seen": asdict(self.seen), "current": self.current,
                "decision": self.decision.to_dict(), "performer": self.performer,
                "outcome": None if self.outcome is None else asdict(self.outcome),
                "result": self.result, "result_true": self.result_true,
                "target": self.target, "success": self.success}


def imitate(model: Model, robot: Any, *, kind: str, initial: str, final: str,
            motion: str = "place", robot_from: str | None = None, tau: float = 0.5,
            confidence: float | None = None, seed: int = 0) -> Episode:
    """Watch a demonstration (``initial`` -> ``final`` by ``motion``), then imitate it on
    an object starting in ``robot_from`` (default: ``initial``). ``confidence``: act only
    if the lower credible bound of the success also clears ``tau`` (see ``decide``)."""
    domain = model.domain
    for what, name in (("kind", kind), ("state", initial), ("state", final)):
        domain.index(what, name)
    start = initial if robot_from is None else robot_from
    domain.index("state", start)
    seen = watch_demonstration(robot, kind=kind, initial=initial, final=final, motion=motion,
                               seed=trial_seed(seed, "demonstrate", kind, initial, final, motion))
    background = start_scene(robot, kind, start, seed=trial_seed(seed, "imitate", kind, start))
    current = perceive_state(robot, background)
    decision = decide(model, kind=kind, initial=seen.initial, final=seen.final, tau=tau,
                      current=current, confidence=confidence)
    target = domain.goals[decision.goal]
    outcome = None
    if decision.ask_human:
        # the human helps the way it demonstrated, but lifts what lies off the table
        helps = motion if motion in domain.motions and current != "off_table" else "place"
        if target != current:  # already there: nothing for the human to do
            robot.demonstrate(OBJECT, motion=helps, target=target)
        performer = "human"
    else:
        outcome = robot.act(OBJECT, decision.action)
        performer = "robot"
    result = perceive_state(robot, background)
    truth = outcome.final_state if outcome is not None else true_state(robot)
    return Episode(kind=kind, demonstrated={"initial": initial, "final": final, "motion": motion},
                   seen=seen, current=current, decision=decision, performer=performer,
                   outcome=outcome, result=result, result_true=truth, target=target,
                   success=result == target and target == final)
