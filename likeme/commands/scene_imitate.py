"""``likeme imitate MODEL --scene SCENE.json``: set the table as the person left it, infer
the rule, ask "did you mean ...?" when not decisive, and finish the job in the closed
tidy loop (the multi-object half of ``likeme imitate``)."""

from __future__ import annotations

import json
from typing import Any

from likeme.base.errors import DataError
from likeme.base.files import load_json, read_bounded
from likeme.core import Costs, Model
from likeme.core.tidying.rules import RuleSet
from likeme.core.tidying.scene import MAX_SCENE_BYTES, Scene
from likeme.loops.tidy_loop import TidyEpisode, TidySettings, tidy_scene
from likeme.robot import Robot

__all__ = ["imitate_scene", "episode_lines", "print_episode"]


def imitate_scene(model: Model, robot: Robot, scene_path: str, *, raw_rules: Any,
                  costs: Costs, seed: int, rule: str | None,
                  appearance: str | None = None) -> TidyEpisode:
    """The tidy episode on ``robot``; ``rule``: the person's answer when asked (None: the
    MAP rule stands); ``appearance``: an appearance model file (the loop's looks)."""
    from likeme.perception.appearance import read_appearance  # noqa: PLC0415

    scene = Scene.read(scene_path, model.domain)
    looks = None if appearance is None else read_appearance(appearance)
    if looks is not None:
        looks.check_kinds(model.domain.kinds, where=str(appearance))
    missing = [o.kind for o in scene.objects if looks is not None and o.kind not in looks.kinds]
    if missing and looks is not None:
        raise DataError(f"{appearance}: no appearance of kind {missing[0]!r} (the file has "
                        f"{', '.join(looks.kinds)}); fit it in the robot's domain")
    rules = RuleSet.from_dict(model.domain, raw_rules, where="--domain")
    if rule is not None:
        rules.index(rule)
    answer = None if rule is None else (lambda _q, _p: rule)
    ambiguous, uncertain = _marked(scene_path, "ambiguous"), _marked(scene_path, "uncertain")
    return tidy_scene(model, robot, rules, scene,
                      settings=TidySettings(costs=costs, appearance=looks), seed=seed,
                      answer=answer, unsure=ambiguous, doubted=uncertain)


def _marked(scene_path: str, mark: str) -> set[str]:
    """Names of the objects ``likeme watch`` marked ``mark`` (``ambiguous``: their kind,
    ``uncertain``: their reading; the file was already validated by Scene.read)."""
    data = load_json(read_bounded(scene_path, limit=MAX_SCENE_BYTES, what="scene"),
                     where=scene_path)
    return {o["name"] for o in data["objects"] if o.get(mark) is True}


def episode_lines(ep: TidyEpisode) -> list[str]:
    """The episode for people: the posterior, the question, every step, the end."""
    post = ", ".join(f"{r} {p:.2f}" for r, p in ep.posterior.as_dict().items())
    lines = [f"rule posterior: {post}"]
    if ep.question:
        lines.append(f"robot asks: {ep.question} -> {ep.rule}")
    if ep.rule is None:
        return [*lines, "no rule to apply: nothing done"]
    lines.append(f"rule {ep.rule!r}: P(the table ends tidy) = {ep.predicted:.2f} planned")
    for n, s in enumerate(ep.steps, start=1):
        what = "asks the person" if s.what == "ask" else s.action
        truth = "" if s.truth in (None, s.seen) else f" (really {s.truth})"
        lines.append(f"step {n}: {s.name} ({s.kind}) -> {s.target}: {what}; "
                     f"sees {s.seen} ({s.source}){truth}")
    lines.append(("complete" if ep.complete else "not complete")
                 + f": {ep.helps} request(s) for help; "
                 + ", ".join(f"{n} {s}" for n, s in ep.final.items()))
    return lines


def print_episode(ep: TidyEpisode, *, as_json: bool) -> None:
    if as_json:
        print(json.dumps(ep.to_dict()))
    else:
        print("\n".join(episode_lines(ep)))
