"""Goal-based imitation in the loop (Algorithm 2 on a robot), the one loop that ``likeme
imitate``, the executed Table I and the demo all run: the human demonstrates (or a
recording is watched), the robot perceives what happened, looks at its own object,
infers the goal, decides, and then acts or asks the human, who then does it.

    from likeme.loops.imitate import imitate
    left, right = model.domain.start_states[:2]
    episode = imitate(model, robot, kind="pear", initial=left, final=right, tau=0.5, seed=0)
    episode.decision.action, episode.performer, episode.success

How a run is scored, once for every caller:

- the robot's own object's state is *perceived* (the camera, as a real robot would);
- asked for help, the human moves the object the way it demonstrated (a lifting motion
  when the object lies where it cannot slide it: off the table);
- success: the object ends in the demonstrated final state (the human's intent), judged
  by the robot's ground truth when it offers one (``robot.state``), else by its camera.
  Both are recorded (``result``: what the camera saw, ``result_true``: the truth).

``approach`` selects Table I's column: ``interactive`` is Algorithm 2 (act when
confident, else ask); ``goal_based`` always runs the decided action (nothing when none can
reach the goal); ``trajectory`` repeats the motion it saw toward the final state it saw.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace
from typing import Any, NamedTuple

from likeme.base.seeds import trial_seed
from likeme.core import Costs, Decision, Model, Planner, decide
from likeme.core.decisions.act_or_ask import PERCEPTION_UNCERTAIN, REASONS
from likeme.core.decisions.pursuit import infer_goal
from likeme.loops.pursue import Move, pursue
from likeme.loops.seen import Seen, watch_demonstration, watch_recording
from likeme.loops.trial import OBJECT, perceive_state, start_scene
from likeme.robot import check_model_domain, true_state
from likeme.robot.boundary import checked

__all__ = ["APPROACHES", "Seen", "Deed", "Done", "Episode", "watch_demonstration",
           "watch_recording", "choose", "look", "perform", "imitate", "score"]

#: Table I's columns, in its order.
APPROACHES = ("trajectory", "goal_based", "interactive")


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


def _help_motion(spec: Any, current: str, motion: str) -> str:
    lifted = spec.motion(lifted=True)
    if motion not in spec.motions or not spec.regions[current].on_table:
        return lifted or motion
    return motion


def choose(model: Model, spec: Any, *, kind: str, seen: Seen, current: str, tau: float,
           approach: str = "interactive", motion: str | None = None,
           confidence: float | None = None, intended: str | None = None) -> tuple[Decision, Deed]:
    """Algorithm 2's decision for the robot's object in ``current`` after watching
    ``seen``, and what ``approach`` then does (see the module doc). ``motion``: how the
    human moved the object (default: the motion seen), used when it is asked to help.
    ``confidence``: acting also needs the success's lower credible bound to clear tau.
    When ``seen`` is uncertain the interactive robot asks the person (reason
    ``perception-uncertain``), who then does what they meant: ``intended`` (default: the
    inferred goal's target, else the final state seen)."""
    if approach not in APPROACHES:
        from likeme.base.errors import UnknownNameError

        raise UnknownNameError("approach", approach, APPROACHES)
    dom = model.domain
    decision = decide(model, kind=kind, initial=seen.initial, final=seen.final, tau=tau,
                      current=current, confidence=confidence, seen_sure=not seen.uncertain)
    if approach == "trajectory":
        if seen.motion not in dom.motions:
            return decision, Deed("nothing")
        return decision, Deed("act", dom.mimic(motion=seen.motion, final=seen.final))
    if decision.action is not None and (approach == "goal_based" or not decision.ask_human):
        return decision, Deed("act", decision.action)
    unsure_eyes = decision.reason == REASONS[PERCEPTION_UNCERTAIN]
    if approach == "goal_based" or (decision.goal is None and not unsure_eyes):
        return decision, Deed("nothing")
    target = dom.goals[decision.goal] if decision.goal is not None else seen.final
    if unsure_eyes and intended is not None:
        target = intended
    help_motion = _help_motion(spec, current, seen.motion if motion is None else motion)
    return decision, Deed("ask", target=target, motion=help_motion)


def look(robot: Any, *, kind: str, start: str, seed: int) -> str:
    """The state the robot perceives its object in, on a fresh scene from ``seed``."""
    return perceive_state(robot, start_scene(robot, kind, start, seed=seed))


def perform(robot: Any, *, kind: str, start: str, deed: Deed, seed: int) -> Done:
    """Do ``deed`` on a fresh scene from ``seed`` (the scene :func:`look` saw)."""
    background = start_scene(robot, kind, start, seed=seed)
    current = perceive_state(robot, background)
    outcome = None
    if deed.what == "act":
        outcome = asdict(robot.act(OBJECT, deed.action))
    elif deed.what == "ask" and deed.target != current:  # there already: nothing to do
        robot.demonstrate(OBJECT, motion=deed.motion, target=deed.target)
    result = perceive_state(robot, background)
    truth = outcome["final_state"] if outcome is not None else true_state(robot, OBJECT)
    return Done(current, result, truth, outcome)


def score(done: Done, intended: str) -> bool:
    """Success: the object ended in the ``intended`` state (see the module doc)."""
    return done.end == intended


@dataclass(frozen=True)
class Episode:
    """One demonstration imitated.

    demonstrated: what the human was told to do (initial, final, motion; None for a
    recording); seen: what the robot perceived; current / decision: the robot's object's
    perceived start state and Algorithm 2's decision; approach; performer: ``robot`` (it
    acted), ``human`` (it asked) or ``nobody``; outcome: the robot's action outcome (None
    unless it acted); result / result_true: the final state the camera saw / the ground
    truth (None if unknown); target: the inferred goal's target state (None if no goal);
    success: the object ended in the intended state (demonstrated final, else the seen one).
    """

    kind: str
    demonstrated: dict[str, str] | None
    seen: Seen
    current: str
    decision: Decision
    approach: str
    performer: str
    outcome: dict[str, Any] | None
    result: str
    result_true: str | None
    target: str | None
    success: bool
    steps: tuple[dict[str, Any], ...] = ()
    ended: str | None = None
    plan: dict[str, Any] | None = None

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["decision"] = self.decision.to_dict()
        d["seen"]["uncertain"] = self.seen.uncertain
        return d


_PERFORMER = {"act": "robot", "ask": "human", "nothing": "nobody"}


def imitate(model: Model, robot: Any, *, kind: str, initial: str | None = None,
            final: str | None = None, motion: str | None = None, seen: Seen | None = None,
            robot_from: str | None = None, tau: float = 0.5, seed: int = 0, run: int = 0,
            approach: str = "interactive", costs: Costs | None = None,
            confidence: float | None = None) -> Episode:
    """Watch a demonstration, then imitate it on an object starting in ``robot_from``
    (default: where the human's started).

    Either script the human (``initial`` -> ``final`` by ``motion``; ``robot`` must also be
    a Demonstrator) or give what was ``seen`` (e.g. :func:`watch_recording` of a recorded,
    unscripted demonstration). ``run``: which repetition (a fresh scene per run).

    ``interactive`` runs the closed loop (:func:`likeme.loops.pursue.pursue`): the planner's
    policy with ``costs`` (default: the paper's ``tau``, one step), executed step by step
    from what the robot perceives; ``steps`` lists every step and ``ended`` how it ended.
    ``confidence``: act only if the success's lower credible bound also clears ``tau``
    (the one-step rule of ``choose``, also for ``interactive``: the bound is one action's)."""
    robot = checked(robot)
    check_model_domain(model.domain, robot.domain)
    dom = model.domain
    dom.index("kind", kind)
    if seen is None:
        for name in (initial, final):
            dom.index("state", name)
        motion = motion or robot.domain.motion(lifted=True)
        seen = watch_demonstration(robot, kind=kind, initial=initial, final=final,
                                   motion=motion, seed=trial_seed(seed, "demonstrate", kind,
                                                                  initial, final, motion))
        demonstrated = {"initial": initial, "final": final, "motion": motion}
    else:
        demonstrated = None
    start = robot_from or (initial if demonstrated else seen.initial)
    dom.index("state", start)
    scene = trial_seed(seed, "imitate", kind, start, run)
    current = look(robot, kind=kind, start=start, seed=scene)
    intended = final if demonstrated else seen.final
    if approach == "interactive" and confidence is None:
        return _closed_loop(model, robot, kind=kind, seen=seen, demonstrated=demonstrated,
                            start=start, scene=scene, current=current, motion=motion,
                            costs=Costs.from_tau(tau) if costs is None else costs,
                            intended=intended)
    decision, deed = choose(model, robot.domain, kind=kind, seen=seen, current=current,
                            tau=tau, approach=approach, motion=motion,
                            confidence=confidence, intended=intended)
    done = perform(robot, kind=kind, start=start, deed=deed, seed=scene)
    target = None if decision.goal is None else dom.goals[decision.goal]
    return Episode(kind=kind, demonstrated=demonstrated, seen=seen, current=current,
                   decision=decision, approach=approach, performer=_PERFORMER[deed.what],
                   outcome=done.outcome, result=done.result, result_true=done.result_true,
                   target=target, success=score(done, intended))


def _closed_loop(model: Model, robot: Any, *, kind: str, seen: Seen,
                 demonstrated: dict[str, str] | None, start: str, scene: int, current: str,
                 motion: str | None, costs: Costs, intended: str) -> Episode:
    """Interactive imitation with the planner, step by step on the scene :func:`look` saw
    (set up again from its seed, as :func:`perform` does). A demonstration perception
    doubts is asked for at once (``perception-uncertain``): the person does what they meant."""
    decision = decide(model, kind=kind, initial=seen.initial, final=seen.final,
                      tau=costs.tau, current=current, seen_sure=not seen.uncertain)
    posterior, goal = (decision.goal_posterior, decision.goal) if costs.horizon == 1 else \
        infer_goal(model, kind=kind, initial=seen.initial, final=seen.final,
                   horizon=costs.horizon)
    background = start_scene(robot, kind, start, seed=scene)
    now = perceive_state(robot, background)
    how = seen.motion if motion is None else motion
    episode = {"kind": kind, "demonstrated": demonstrated, "seen": seen, "current": current,
               "decision": decision, "approach": "interactive"}
    if decision.reason == REASONS[PERCEPTION_UNCERTAIN]:
        if intended != now:
            robot.demonstrate(OBJECT, motion=_help_motion(robot.domain, now, how),
                              target=intended)
        after, truth = perceive_state(robot, background), true_state(robot, OBJECT)
        move = Move(costs.horizon, now, "ask", None, decision.reason, 0.0, after, truth, None)
        done = Done(now, after, truth, None)
        return Episode(**episode, performer="human", outcome=None, result=after,
                       result_true=truth, target=intended, success=score(done, intended),
                       steps=(asdict(move),), ended="asked")
    if goal is None:  # no goal aims where the demonstration ended: nothing to pursue
        done = Done(now, now, true_state(robot, OBJECT), None)
        return Episode(**episode, performer="nobody", outcome=None, result=now,
                       result_true=done.result_true, target=None,
                       success=score(done, intended), ended="failed")

    def human(state: str, target: str) -> None:
        robot.demonstrate(OBJECT, motion=_help_motion(robot.domain, state, how), target=target)

    p = pursue(robot, Planner(model), kind=kind, goal=goal, costs=costs, background=background,
               current=now, human=human, truth=lambda: true_state(robot, OBJECT))
    last = p.moves[-1] if p.moves else None
    done = Done(now, now if last is None else last.seen,
                true_state(robot, OBJECT) if last is None else last.truth,
                None if last is None else last.outcome)
    steps = p.to_dict()["moves"]
    if costs.horizon > 1:   # the decision acted on: the plan's first step, H-step posterior
        episode["decision"] = _acted(model, decision, p.plan, posterior)
    return Episode(**episode, performer=p.performer, outcome=done.outcome, result=done.result,
                   result_true=done.result_true, target=model.domain.goals[goal],
                   success=score(done, intended), steps=tuple(steps), ended=p.ended,
                   plan=p.plan.to_dict())


def _acted(model: Model, decision: Decision, plan: Any, posterior: dict[str, float]) -> Decision:
    """The Decision the robot acted on in a plan over several steps: the plan's goal (from
    the ``posterior`` over H-step plans), its first step (``action``, ``ask_human``,
    ``reason``) and ``p_success`` had it acted now; the action posterior given that goal."""
    d = model.domain
    k, c, g = (d.index("kind", plan.kind), d.index("state", plan.current),
               d.index("goal", plan.goal))
    row = model.goals.action_given_goal_[k, c, g]
    return replace(decision, goal=plan.goal, goal_posterior=dict(posterior),
                   action=plan.action, action_posterior=dict(zip(d.actions, row.tolist(),
                                                                 strict=True)),
                   p_success=float(plan.p_act), ask_human=bool(plan.ask), reason=plan.reason)
