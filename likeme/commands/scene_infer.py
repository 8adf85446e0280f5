"""``likeme infer MODEL --scene SCENE.json``: the rule behind a tidy-up demonstration
and the plan that finishes the job (the multi-object half of ``likeme infer``)."""

from __future__ import annotations

import json
from typing import Any

from likeme.commands.show import table
from likeme.core import Costs, Model
from likeme.core.tidying.rule_inference import outcome_given_target, rule_posterior
from likeme.core.tidying.rules import RuleSet
from likeme.core.tidying.scene import Scene
from likeme.core.tidying.tidy import TidyPlanner
from likeme.loops.tidy_loop import question

__all__ = ["infer_scene", "describe_scene", "print_scene"]


def infer_scene(model: Model, scene_path: str, *, raw_rules: Any,
                costs: Costs) -> dict[str, Any]:
    """The rule posterior of the scene file and the tidy plan under the MAP rule (from
    where each object is now: its ``final`` state), as a JSON-able dict."""
    scene = Scene.read(scene_path, model.domain)
    rules = RuleSet.from_dict(model.domain, raw_rules, where="--domain")
    outcome = outcome_given_target(model.transitions, horizon=costs.horizon)
    post = rule_posterior(rules, scene, outcome=outcome)
    result: dict[str, Any] = {"rules": post.as_dict(), "rule": post.rule, "p": post.p,
                              "decisive": post.decisive, "explained": post.explained,
                              "threshold": rules.threshold, "ask": question(post)}
    job = None
    if post.rule is not None:
        current = {o.name: (o.kind, o.final) for o in scene.objects}
        job = TidyPlanner(model, costs=costs).plan(rules, post.rule, current)
    result["plan"] = None if job is None else job.to_dict()
    return result


def describe_scene(result: dict[str, Any]) -> str:
    """The rule posterior and the plan, for people."""
    rows = [[name, p, "*" if name == result["rule"] else ""]
            for name, p in result["rules"].items()]
    lines = [table(["rule", "P(rule | demonstration)", ""], rows), ""]
    if result["ask"]:
        lines.append(f"ask the person: {result['ask']} "
                     f"(P = {result['p']:.2f} < {result['threshold']:g})")
    plan = result["plan"]
    if plan is None:
        return "\n".join(lines)
    if not plan["tasks"]:
        lines.append(f"nothing to do: the table already follows {plan['rule']!r}")
    for n, t in enumerate(plan["tasks"], start=1):
        what = "ask the person" if t["now"] == "ask" else t["now"]
        lines.append(f"{n}. {t['name']} ({t['kind']}, {t['current']} -> {t['target']}): "
                     f"{what}; P = {t['p_self']:.2f} by itself")
    if plan["satisfied"]:
        lines.append(f"already fine: {', '.join(plan['satisfied'])}")
    lines.append(f"P(the table ends tidy) = {plan['p_complete']:.2f}, "
                 f"{plan['p_self']:.2f} without help; {plan['asks']} request(s) for help")
    return "\n".join(lines)


def print_scene(result: dict[str, Any], *, as_json: bool) -> None:
    print(json.dumps(result) if as_json else describe_scene(result))

