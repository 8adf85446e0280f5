"""Whether the simulator can build a domain: geometry, skills it has with parameters they
take, and kinds MuJoCo compiles (``likeme.world.tabletop.Tabletop`` checks every domain it
is given; the tests check files with it directly)."""

from __future__ import annotations

from likeme.base.errors import DomainError
from likeme.spec import DomainSpec
from likeme.world import objects, skills

__all__ = ["check_domain"]


def check_domain(domain: DomainSpec) -> dict[str, float]:
    """Refuse a domain the simulator cannot build (no regions, a kind without a
    definition or that MuJoCo cannot compile, a skill it lacks, bad skill parameters);
    the resting height [m] of each kind."""
    src = domain.source
    if not domain.has_geometry:
        raise DomainError(f"{src}: the simulator needs [table] and [regions.STATE] for "
                          "every state")
    for name, action in domain.actions.items():
        if action.skill not in skills.SKILLS:
            raise DomainError(f"{src}: actions.{name}.skill: the simulator has no skill "
                              f"{action.skill!r}; valid: {', '.join(skills.SKILLS)}")
        known = skills.SKILL_PARAMS[action.skill]
        for p in action.params:
            if p not in known:
                valid = ", ".join(known) or "(none)"
                raise DomainError(f"{src}: actions.{name}.params.{p}: unknown parameter of "
                                  f"skill {action.skill!r}; valid: {valid}")
            problem = skills.param_problem(p, action.params[p])
            if problem:
                raise DomainError(f"{src}: actions.{name}.params.{p}: {problem}")
    heights = {}
    for kind in domain.domain.kinds:
        if kind not in domain.kinds:
            raise DomainError(f"{src}: kinds.{kind}: not a built-in kind; define it in "
                              "a [kinds.NAME] table (builtin, geoms, mjcf or mesh)")
        heights[kind] = objects.probe(kind, domain.kinds[kind], where=src)
    return heights
