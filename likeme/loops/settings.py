"""What :func:`likeme.loops.imitate.imitate` is shown and how it imitates: frozen settings,
checked on construction (one line naming the value and the valid choices).

    from likeme.loops.settings import Demonstration, ImitateSettings
    kind, (start, end), motion = d.kinds[0], d.start_states[:2], d.motions[0]  # d: a Domain
    shown = Demonstration(kind=kind, initial=start, final=end, motion=motion)
    closed = ImitateSettings()                                  # the closed loop, tau 0.5
    once = ImitateSettings.one_step("goal_based", tau=0.6)      # Table I's goal-based column
    careful = ImitateSettings.one_step(confidence=0.9)          # act only on a sure bound

Two rules decide what the robot does. ``closed_loop``: the planner's policy with
``costs``, executed step by step from what the robot perceives
(:func:`likeme.loops.pursue.pursue`); it is the interactive approach's, without a
confidence bound. ``one_step``: Algorithm 2's single decision (``choose``), then one
deed; every approach has it, and a confidence bound needs it (the bound is one action's).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

from likeme.base.errors import DataError, UnknownNameError
from likeme.core import Costs
from likeme.loops.seen import Seen
from likeme.perception.appearance import AppearanceModel

__all__ = ["Approach", "APPROACHES", "Rule", "RULES", "ImitateSettings", "Demonstration",
           "TidySettings", "DEFAULT_TAU", "PAPER_COSTS"]

#: Table I's columns: ``trajectory`` repeats the motion seen toward the final state seen;
#: ``goal_based`` always runs the decided action; ``interactive`` acts when confident,
#: else asks (Algorithm 2).
Approach = Literal["trajectory", "goal_based", "interactive"]
#: Table I's columns, in its order.
APPROACHES: tuple[Approach, ...] = get_args(Approach)
#: How the decision is made and carried out (module doc).
Rule = Literal["closed_loop", "one_step"]
RULES: tuple[Rule, ...] = get_args(Rule)
#: The paper's act-or-ask threshold, and its costs (one step).
DEFAULT_TAU = 0.5
PAPER_COSTS = Costs.from_tau(DEFAULT_TAU)
#: The tidy loop's costs unless told (likeme.core.Costs' defaults).
TIDY_COSTS = Costs()


@dataclass(frozen=True)
class ImitateSettings:
    """How the robot imitates: ``approach`` (one of APPROACHES), ``rule`` (one of RULES),
    ``costs`` (the planner's; ``costs.tau`` is the one-step rule's threshold) and
    ``confidence`` (one-step only: acting also needs the success's lower credible bound
    to clear tau). The default: the interactive closed loop at the paper's tau, one step."""

    approach: Approach = "interactive"
    rule: Rule = "closed_loop"
    costs: Costs = PAPER_COSTS
    confidence: float | None = None

    def __post_init__(self) -> None:
        if self.approach not in APPROACHES:
            raise UnknownNameError("approach", self.approach, APPROACHES)
        if self.rule not in RULES:
            raise UnknownNameError("rule", self.rule, RULES)
        if self.rule == "closed_loop" and (self.approach != "interactive"
                                           or self.confidence is not None):
            raise DataError(f"the closed loop is the interactive approach's, without a "
                            f"confidence bound (got approach {self.approach!r}, confidence "
                            f"{self.confidence!r}); use rule 'one_step'")

    @classmethod
    def one_step(cls, approach: Approach = "interactive", *, tau: float = DEFAULT_TAU,
                 confidence: float | None = None) -> ImitateSettings:
        """The one-step rule of ``approach`` at threshold ``tau``."""
        return cls(approach=approach, rule="one_step", costs=Costs.from_tau(tau),
                   confidence=confidence)

    @property
    def tau(self) -> float:
        """The act-or-ask threshold."""
        return self.costs.tau


@dataclass(frozen=True)
class Demonstration:
    """What the robot is shown: a scripted human moves a ``kind`` object ``initial`` ->
    ``final`` by ``motion`` (default: the domain's first lifting motion; the robot must
    also be a Demonstrator), or what was ``seen`` of an unscripted one (e.g.
    :func:`likeme.loops.seen.watch_recording`; ``motion`` then is how the human helps when
    asked, default the motion seen). ``robot_from``: where the robot's own object starts
    (default: where the human's did)."""

    kind: str
    initial: str | None = None
    final: str | None = None
    motion: str | None = None
    seen: Seen | None = None
    robot_from: str | None = None

    def __post_init__(self) -> None:
        if self.seen is None and (self.initial is None or self.final is None):
            raise DataError("a scripted demonstration needs its initial and final states "
                            "(or give what was seen)")
        if self.seen is not None and (self.initial, self.final) != (None, None):
            raise DataError("a demonstration is either scripted (initial, final) or seen, "
                            "not both")


@dataclass(frozen=True, eq=False)
class TidySettings:
    """How the robot tidies a table (likeme.loops.tidy_loop.tidy_scene): ``costs`` (the
    planner's; default ``Costs()``), ``motion`` (how the person moves an object when asked;
    default the domain's lifting motion), ``appearance`` (the kinds' looks, for telling
    objects apart in the loop's looks) and ``camera`` (False: go by the actions' reports
    even on a robot with a camera)."""

    costs: Costs = TIDY_COSTS
    motion: str | None = None
    appearance: AppearanceModel | None = None
    camera: bool = True

    def __post_init__(self) -> None:
        if not isinstance(self.costs, Costs):
            raise DataError(f"costs must be a likeme.core.Costs, got {type(self.costs).__name__}")
