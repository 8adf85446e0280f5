"""What happens to the robot's object once the robot has decided: the deed (act, ask the
human, or nothing), done on a fresh scene and scored -- the one-step rule's half of
``likeme.loops.imitate``, shared with the executed Table I (``likeme.experiments.executed``).

    current = look(robot, kind="pear", start=left, seed=scene)
    done = perform(robot, kind="pear", start=left, deed=Deed("act", action), seed=scene)
    score(done, intended=right)
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any, NamedTuple

from likeme.loops.trial import OBJECT, demonstrating, perceive_state, start_scene
from likeme.robot import Robot, true_state

__all__ = ["Deed", "Done", "look", "perform", "score"]


class Deed(NamedTuple):
    """What happens to the robot's object: ``act`` (the robot runs ``action``), ``ask``
    (the human moves it to ``target`` by ``motion``) or ``nothing``."""

    what: str
    action: str | None = None
    target: str | None = None
    motion: str | None = None


@dataclass(frozen=True)
class Done:
    """A deed done on a fresh scene: the state perceived before (``current``) and after
    (``result``), the ground truth after (None if the robot has none), the robot's
    action outcome as a dict (None unless it acted)."""

    current: str
    result: str
    result_true: str | None
    outcome: dict[str, Any] | None

    @property
    def end(self) -> str:
        """Where the object ended, as scored: the ground truth, else the camera."""
        return self.result if self.result_true is None else self.result_true


def look(robot: Robot, *, kind: str, start: str, seed: int) -> str:
    """The state the robot perceives its object in, on a fresh scene from ``seed``."""
    return perceive_state(robot, start_scene(robot, kind, start, seed=seed))


def perform(robot: Robot, *, kind: str, start: str, deed: Deed, seed: int) -> Done:
    """Do ``deed`` on a fresh scene from ``seed`` (the scene :func:`look` saw)."""
    background = start_scene(robot, kind, start, seed=seed)
    current = perceive_state(robot, background)
    outcome = None
    if deed.what == "act" and deed.action is not None:
        outcome = asdict(robot.act(OBJECT, deed.action))
    elif (deed.what == "ask" and deed.target is not None and deed.motion is not None
          and deed.target != current):  # there already: nothing to do
        demonstrating(robot).demonstrate(OBJECT, motion=deed.motion, target=deed.target)
    result = perceive_state(robot, background)
    truth = outcome["final_state"] if outcome is not None else true_state(robot, OBJECT)
    return Done(current, result, truth, outcome)


def score(done: Done, intended: str) -> bool:
    """Success: the object ended in the ``intended`` state (the human's intent), judged by
    the robot's ground truth when it offers one, else by its camera."""
    return done.end == intended
