"""``likeme imitate``: the human demonstrates (or a recorded demonstration is watched), the
robot watches, infers the goal, and acts or asks (Algorithm 2 in the loop, on the
simulated tabletop or any robot)."""

from __future__ import annotations

import argparse
import json
from typing import TYPE_CHECKING, Any

from likeme.commands import belief, imitate_place
from likeme.commands.costflags import add_cost_arguments, costs_from_args
from likeme.commands.robot_options import add_robot_options, robot_factory
from likeme.core.decisions.act_or_ask import PERCEPTION_UNCERTAIN, REASONS

if TYPE_CHECKING:
    from likeme.core import Costs, Model
    from likeme.loops.explore import RobotFactory
    from likeme.loops.imitate import Episode

HELP = "watch a (simulated or recorded) human, infer the goal, then imitate it or ask for help"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("model", help="model file (likeme learn ... -o MODEL), or a log / "
                                      "counts file / 'gambit' to learn from")
    parser.add_argument("--kind", default=None, help="object kind (default: the domain's first)")
    parser.add_argument("--from", dest="initial", default=None,
                        help="where the human's object starts (default: the first start state)")
    parser.add_argument("--to", dest="final", default=None,
                        help="where the human puts it (default: the next start state)")
    parser.add_argument("--motion", default=None,
                        help="how the human moves it: a motion of the domain (default: the "
                             "first that lifts the object)")
    parser.add_argument("--recording", metavar="FOLDER", default=None,
                        help="watch this recorded, unscripted demonstration (a frame folder, "
                             "see `likeme watch`) instead of scripting the human")
    parser.add_argument("--scene", metavar="SCENE.json", default=None,
                        help="a tidy-up demonstration of several objects (likeme watch "
                             "--json): infer the rule and finish the job")
    parser.add_argument("--rule", default=None,
                        help="with --scene: the person's answer when the robot asks "
                             "'did you mean ...?' (default: its most probable rule)")
    parser.add_argument("--appearance", metavar="FILE", default=None,
                        help="with --scene: the kinds' looks (likeme fit-appearance), to "
                             "tell the objects apart each time the robot looks again")
    parser.add_argument("--robot-from", dest="robot_from", default=None,
                        help="where the robot's object starts (default: as the human's)")
    belief.add_arguments(parser)
    parser.add_argument("--budget", type=int, default=None, metavar="N",
                        help="demonstration-directed exploration: when the decision is "
                             "'unsure', first try up to N trials of the rows that decide it "
                             "(appended to MODEL, which must then be a .jsonl log), then "
                             "decide again and act")
    parser.add_argument("--teacher", metavar="DEMOS.jsonl", default=None,
                        help="keep the demonstrations watched in this file (appended) and "
                             "spend --budget trials every demonstration where they say the "
                             "person's next decisions lie (likeme.loops.teacher_loop)")
    parser.add_argument("--seed", type=int, default=0, help="seed (default 0)")
    parser.add_argument("--json", action="store_true", help="print the episode as JSON")
    add_cost_arguments(parser)
    add_robot_options(parser)
    imitate_place.add_arguments(parser)   # a continuous model: the goal is a place


def story(ep: Episode) -> list[str]:
    """The episode told in a few lines."""
    d, s, demo = ep.decision, ep.seen, ep.demonstrated
    posterior = ", ".join(f"{g} {p:.2f}" for g, p in d.goal_posterior.items())
    lines = [] if demo is None else [
        f"human: moves the {ep.kind} {demo['initial']} -> {demo['final']} by {demo['motion']}"]
    doubt = (f"; uncertain (confidence {s.confidence:.2f}: {', '.join(s.doubts)})"
             if s.uncertain else "")
    lines += [f"robot saw: {s.initial} -> {s.final}, {s.motion} ({s.frames_used} frames"
              + (f", {s.frames_skipped} unusable" if s.frames_skipped else "") + ")" + doubt,
              f"goal posterior: {posterior}  => goal {d.goal}",
              f"its own object is {ep.current}"]
    plan = ep.plan or {}
    if d.reason == REASONS[PERCEPTION_UNCERTAIN]:
        lines.append("it is not sure of what it saw: it asks the person rather than act "
                     "(perception-uncertain)")
    elif plan and plan["costs"]["horizon"] > 1:
        lines.append(f"plan over {plan['costs']['horizon']} steps: {plan['now']} now "
                     f"({plan['reason']}); P = {plan['p_self']:.2f} by itself, "
                     f"{plan['p_ask']:.2f} by asking; {plan['expected_actions']:.1f} actions "
                     "expected")
    elif d.action is None:
        lines.append(f"no action of mine can reach {ep.target} from {ep.current} ({d.reason})")
    else:
        bound = "" if d.p_lower is None else f", {d.confidence:g} lower bound {d.p_lower:.2f}"
        lines.append(f"best action: {d.action}, P(success) = {d.p_success:.2f}{bound} "
                     f"(tau {d.tau}): {d.reason}")
    if len(ep.steps) > 1:
        for st in ep.steps:
            what = ("asks the human" if st["do"] == "ask" else st["action"])
            truth = "" if st["truth"] in (None, st["seen"]) else f" (really {st['truth']})"
            lines.append(f"step {plan['costs']['horizon'] - st['steps_left'] + 1}: in "
                         f"{st['state']}, {what} (P = {st['p_self']:.2f} by itself from "
                         f"here) -> sees {st['seen']}{truth}")
        lines.append(f"ended: {ep.ended}; the last move by the {ep.performer}")
    elif ep.performer == "human":
        lines.append(f"robot: asks the human to put the {ep.kind} {ep.target}; the human does")
    elif ep.performer == "robot":
        o = ep.outcome or {}
        how = "motion completed" if o.get("completed") else f"failed ({o.get('reason')})"
        lines.append(f"robot: {d.action} ... {how}")
    else:
        lines.append("robot: does nothing")
    truth = "" if ep.result_true in (None, ep.result) else f" (really {ep.result_true})"
    lines.append(f"robot sees the {ep.kind} {ep.result}{truth}: "
                 + ("success" if ep.success else "not the goal"))
    return lines


def _scripted(args: argparse.Namespace, spec: Any) -> dict[str, Any]:
    """The scripted human's demonstration, defaults from the domain."""
    from likeme.base.errors import UnknownNameError

    dom = spec.domain
    initial = args.initial or dom.start_states[0]
    others = [s for s in (*dom.start_states, *dom.states) if s != initial]
    final = args.final or others[0]
    motion = args.motion or spec.motion(lifted=True) or next(iter(spec.motions))
    for flag, state in (("--from", initial), ("--to", final)):
        dom.index("state", state, where=flag)
    if motion not in spec.motions:
        raise UnknownNameError("motion", motion, list(spec.motions), where="--motion")
    return {"initial": initial, "final": final, "motion": motion}


def run(args: argparse.Namespace) -> int:
    from likeme.base.errors import DataError
    from likeme.experiments import model_from
    from likeme.loops.imitate import Demonstration, ImitateSettings, imitate, watch_recording
    from likeme.robot import check_model_domain

    if (place := imitate_place.model_of(args)) is not None:
        return imitate_place.run(args, place)
    prior, confidence = belief.check(args)
    factory = robot_factory(args)
    spec = factory.spec()
    model = belief.with_prior(model_from(args.model, spec.domain), prior)
    check_model_domain(model.domain, spec)
    costs = costs_from_args(args, actions=model.domain.actions, file_costs=spec.costs,
                            file_horizon=spec.horizon)
    if args.scene is not None:
        return _run_scene(args, factory, model, costs, spec)
    if args.appearance is not None:
        raise DataError("--appearance tells the objects of a --scene apart; give --scene")
    if args.rule is not None:
        raise DataError("--rule answers the robot's question about a --scene; give --scene")
    dom = model.domain
    kind = args.kind or dom.kinds[0]
    dom.index("kind", kind, where="--kind")
    if args.robot_from is not None:
        dom.index("state", args.robot_from, where="--robot-from")
    if args.budget is not None and not str(args.model).endswith(".jsonl"):
        raise DataError(f"--budget appends trials to an exploration log: give a .jsonl log as "
                        f"MODEL, not {args.model}")
    if args.recording is not None:
        given = [f for f, v in (("--from", args.initial), ("--to", args.final),
                                ("--motion", args.motion)) if v is not None]
        if given:
            raise DataError(f"{given[0]} scripts the human; with --recording the robot "
                            "watches what the human did")
        how: dict[str, Any] = {"seen": watch_recording(args.recording, domain=spec)}
    else:
        how = _scripted(args, spec)
    shown = Demonstration(kind=kind, robot_from=args.robot_from, **how)
    # without --confidence the closed loop (the planner, step by step); with it the
    # one-step rule, whose bound is one action's
    settings = (ImitateSettings(costs=costs) if confidence is None else
                ImitateSettings(rule="one_step", costs=costs, confidence=confidence))

    def episode_now(model: Any) -> Episode:
        robot = factory()
        try:
            return imitate(model, robot, demonstration=shown, settings=settings,
                           seed=args.seed)
        finally:
            close = getattr(robot, "close", None)
            if callable(close):
                close()

    episode, lines = episode_now(model), list[str]()
    if args.teacher is not None:  # a policy over demonstrations (likeme.loops.teacher_loop)
        from likeme.commands.imitate_teacher import spend_for_teacher
        lines = story(episode) + spend_for_teacher(args, episode, costs.tau, prior, factory)
        episode = episode_now(belief.with_prior(model_from(args.model, spec.domain), prior))
    elif args.budget is not None and episode.decision.reason == "unsure":
        lines, model = _settle(args, episode, costs.tau, prior, factory)
        lines = story(episode) + lines
        episode = episode_now(belief.with_prior(model_from(args.model, spec.domain), prior))
    if args.json:
        print(json.dumps(episode.to_dict()))
    else:
        for line in lines + story(episode):
            print(line)
    return 0


def _run_scene(args: argparse.Namespace, factory: RobotFactory, model: Model, costs: Costs,
               spec: Any) -> int:
    from likeme.base.errors import DataError
    from likeme.commands.scene_imitate import imitate_scene, print_episode

    given = [f for f, v in (("--kind", args.kind), ("--from", args.initial),
                            ("--to", args.final), ("--recording", args.recording),
                            ("--robot-from", args.robot_from), ("--budget", args.budget),
                            ("--teacher", args.teacher))
             if v is not None]
    if given:
        raise DataError(f"--scene replaces {given[0]}: the scene names every object")
    robot = factory()
    try:
        episode = imitate_scene(model, robot, args.scene, raw_rules=spec.rules, costs=costs,
                                seed=args.seed, rule=args.rule, appearance=args.appearance)
    finally:
        close = getattr(robot, "close", None)
        if callable(close):
            close()
    print_episode(episode, as_json=args.json)
    return 0


def _settle(args: argparse.Namespace, episode: Episode, tau: float,
            prior: float | str | None, factory: RobotFactory) -> tuple[list[str], Model]:
    """Directed trials for an unsure decision; the lines told and the relearned model."""
    from likeme.base.errors import DataError
    from likeme.core import learn
    from likeme.loops.explore import ExploreSettings
    from likeme.loops.explore.directed import DEFAULT_BELIEF, DirectedSettings, explore_directed

    d = episode.decision
    if d.goal is None:  # an unsure decision always has a goal it is unsure about
        raise DataError(f"--budget: the decision for the {episode.kind} has no goal to try "
                        "for")
    result = explore_directed(
        factory, settings=ExploreSettings(log=args.model, seed=args.seed),
        directed=DirectedSettings(budget=args.budget, focus=(episode.kind, d.current, d.goal),
                                  belief=DEFAULT_BELIEF if prior is None else prior, tau=tau))
    tried = sorted({r["action"] for r in result.records})
    lines = [f"unsure: the robot tries the rows that decide it first ({result.ran} trials now, "
             f"{len(result.records)} in all, of {', '.join(tried)} from {d.current}; "
             f"appended to {args.model})", "then it watches again and decides:"]
    return lines, belief.with_prior(learn(args.model, domain=factory.spec().domain), prior)
