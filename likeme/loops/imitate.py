"""Goal-based imitation in the loop (Algorithm 2 on a robot), the one loop that ``likeme
imitate``, the executed Table I and the demo all run: the human demonstrates (or a
recording is watched), the robot perceives what happened, looks at its own object,
infers the goal, decides, and then acts or asks the human, who then does it.

    from likeme.loops.imitate import Demonstration, ImitateSettings, imitate
    left, right = model.domain.start_states[:2]
    shown = Demonstration(kind="pear", initial=left, final=right)
    episode = imitate(model, robot, demonstration=shown, settings=ImitateSettings(), seed=0)
    episode.decision.action, episode.performer, episode.success

How a run is scored, once for every caller:

- the robot's own object's state is *perceived* (the camera, as a real robot would);
- asked for help, the human moves the object the way it demonstrated (a lifting motion
  when the object lies where it cannot slide it: off the table);
- success: the object ends in the demonstrated final state (the human's intent), judged
  by the robot's ground truth when it offers one (``robot.state``), else by its camera.
  Both are recorded (``result``: what the camera saw, ``result_true``: the truth).

``ImitateSettings.approach`` selects Table I's column: ``interactive`` is Algorithm 2 (act
when confident, else ask); ``goal_based`` always runs the decided action (nothing when none
can reach the goal); ``trajectory`` repeats the motion it saw toward the final state it
saw. ``ImitateSettings.rule`` chooses between the closed loop and the one-step rule
(likeme.loops.settings).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace
from typing import Any, TypedDict

from likeme.base.errors import DataError
from likeme.base.seeds import trial_seed
from likeme.core import Costs, Decision, Model, Plan, Planner, decide
from likeme.core.decisions.act_or_ask import PERCEPTION_UNCERTAIN, REASONS
from likeme.core.decisions.pursuit import infer_goal
from likeme.loops.deed import Deed, Done, look, perform, score
from likeme.loops.pursue import Move, pursue
from likeme.loops.seen import Seen, watch_demonstration, watch_recording
from likeme.loops.settings import APPROACHES, Approach, Demonstration, ImitateSettings
from likeme.loops.trial import OBJECT, demonstrating, perceive_state, start_scene
from likeme.robot import Robot, check_model_domain, true_state
from likeme.robot.boundary import checked
from likeme.spec import DomainSpec

__all__ = ["APPROACHES", "Approach", "Demonstration", "ImitateSettings", "Seen", "Deed",
           "Done", "Episode", "watch_demonstration", "watch_recording", "choose", "look",
           "perform", "imitate", "score"]


def _help_motion(spec: DomainSpec, current: str, motion: str) -> str:
    lifted = spec.motion(lifted=True)
    if motion not in spec.motions or not spec.regions[current].on_table:
        return lifted or motion
    return motion


def choose(model: Model, spec: DomainSpec, *, kind: str, seen: Seen, current: str,
           settings: ImitateSettings, motion: str | None = None,
           intended: str | None = None) -> tuple[Decision, Deed]:
    """Algorithm 2's decision (the one-step rule: ``settings.rule`` must be ``one_step``)
    for the robot's object in ``current`` after watching ``seen``, and what
    ``settings.approach`` then does (see the module doc). ``motion``: how the human moved
    the object (default: the motion seen), used when it is asked to help.
    ``settings.confidence``: acting also needs the success's lower credible bound to clear
    tau. When ``seen`` is uncertain the interactive robot asks the person (reason
    ``perception-uncertain``), who then does what they meant: ``intended`` (default: the
    inferred goal's target, else the final state seen)."""
    if settings.rule != "one_step":
        raise DataError(f"choose is the one-step rule; got settings with rule "
                        f"{settings.rule!r}")
    approach = settings.approach
    dom = model.domain
    decision = decide(model, kind=kind, initial=seen.initial, final=seen.final,
                      tau=settings.tau, current=current, confidence=settings.confidence,
                      seen_sure=not seen.uncertain)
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
    approach: Approach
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
#: Imitation unless told: the interactive closed loop at the paper's tau.
DEFAULT_IMITATION = ImitateSettings()


def imitate(model: Model, robot: Robot, *, demonstration: Demonstration,
            settings: ImitateSettings = DEFAULT_IMITATION, seed: int = 0,
            run: int = 0) -> Episode:
    """Watch ``demonstration``, then imitate it on an object starting in its
    ``robot_from`` (default: where the human's started), as ``settings`` say.

    A scripted demonstration (``initial`` -> ``final`` by ``motion``) needs a robot that is
    also a Demonstrator; a ``seen`` one was watched already (e.g. :func:`watch_recording`
    of a recorded, unscripted demonstration). ``run``: which repetition (a fresh scene per
    run).

    ``settings.rule``: ``closed_loop`` runs :func:`likeme.loops.pursue.pursue`, the
    planner's policy with ``settings.costs`` executed step by step from what the robot
    perceives (``steps`` lists every step and ``ended`` how it ended); ``one_step`` is
    :func:`choose` and one deed (every approach; a confidence bound needs it)."""
    robot = checked(robot)
    check_model_domain(model.domain, robot.domain)
    dom = model.domain
    shown = demonstration
    kind, motion = shown.kind, shown.motion
    dom.index("kind", kind)
    demonstrated: dict[str, str] | None = None
    if shown.seen is None:
        initial, final = shown.initial, shown.final
        if initial is None or final is None:  # refused by Demonstration already
            raise DataError("a scripted demonstration needs its initial and final states")
        for name in (initial, final):
            dom.index("state", name)
        motion = motion or robot.domain.motion(lifted=True)
        seen = watch_demonstration(demonstrating(robot), kind=kind, initial=initial, final=final,
                                   motion=motion, seed=trial_seed(seed, "demonstrate", kind,
                                                                  initial, final, motion))
        demonstrated = {"initial": initial, "final": final, "motion": motion}
        start, intended = shown.robot_from or initial, final
    else:
        seen = shown.seen
        start, intended = shown.robot_from or seen.initial, seen.final
    dom.index("state", start)
    scene = trial_seed(seed, "imitate", kind, start, run)
    current = look(robot, kind=kind, start=start, seed=scene)
    if settings.rule == "closed_loop":
        return _closed_loop(model, robot, kind=kind, seen=seen, demonstrated=demonstrated,
                            start=start, scene=scene, current=current, motion=motion,
                            costs=settings.costs, intended=intended)
    decision, deed = choose(model, robot.domain, kind=kind, seen=seen, current=current,
                            settings=settings, motion=motion, intended=intended)
    done = perform(robot, kind=kind, start=start, deed=deed, seed=scene)
    target = None if decision.goal is None else dom.goals[decision.goal]
    return Episode(kind=kind, demonstrated=demonstrated, seen=seen, current=current,
                   decision=decision, approach=settings.approach,
                   performer=_PERFORMER[deed.what], outcome=done.outcome, result=done.result,
                   result_true=done.result_true, target=target, success=score(done, intended))


class _Shown(TypedDict):
    """The fields every closed-loop Episode shares."""

    kind: str
    demonstrated: dict[str, str] | None
    seen: Seen
    current: str
    approach: Approach


def _closed_loop(model: Model, robot: Robot, *, kind: str, seen: Seen,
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
    shown = _Shown(kind=kind, demonstrated=demonstrated, seen=seen, current=current,
                   approach="interactive")
    if decision.reason == REASONS[PERCEPTION_UNCERTAIN]:
        if intended != now:
            demonstrating(robot).demonstrate(OBJECT, motion=_help_motion(robot.domain, now, how),
                                      target=intended)
        after, truth = perceive_state(robot, background), true_state(robot, OBJECT)
        move = Move(costs.horizon, now, "ask", None, decision.reason, 0.0, after, truth, None)
        done = Done(now, after, truth, None)
        return Episode(**shown, decision=decision, performer="human", outcome=None,
                       result=after, result_true=truth, target=intended,
                       success=score(done, intended), steps=(asdict(move),), ended="asked")
    if goal is None:  # no goal aims where the demonstration ended: nothing to pursue
        done = Done(now, now, true_state(robot, OBJECT), None)
        return Episode(**shown, decision=decision, performer="nobody", outcome=None,
                       result=now, result_true=done.result_true, target=None,
                       success=score(done, intended), ended="failed")

    def human(state: str, target: str) -> None:
        demonstrating(robot).demonstrate(OBJECT, motion=_help_motion(robot.domain, state, how),
                                  target=target)

    p = pursue(robot, Planner(model), kind=kind, goal=goal, costs=costs, background=background,
               current=now, human=human, truth=lambda: true_state(robot, OBJECT))
    last = p.moves[-1] if p.moves else None
    done = Done(now, now if last is None else last.seen,
                true_state(robot, OBJECT) if last is None else last.truth,
                None if last is None else last.outcome)
    steps = p.to_dict()["moves"]
    if costs.horizon > 1:   # the decision acted on: the plan's first step, H-step posterior
        decision = _acted(model, decision, p.plan, posterior)
    return Episode(**shown, decision=decision, performer=p.performer, outcome=done.outcome,
                   result=done.result, result_true=done.result_true,
                   target=model.domain.goals[goal], success=score(done, intended),
                   steps=tuple(steps), ended=p.ended, plan=p.plan.to_dict())


def _acted(model: Model, decision: Decision, plan: Plan, posterior: dict[str, float]) -> Decision:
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
