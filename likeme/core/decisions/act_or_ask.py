"""Act or ask: the one place where the robot's decision rule lives.

The paper's rule (Algorithm 2, last lines): the robot acts with its own body when the
chosen action's predicted probability of reaching the goal is at least ``tau``, and asks
the human otherwise. Two cases come before it: no action of the robot's can reach the
goal (``impossible``), and the chosen action was never tried from where the object is
(``unexplored``: its probability is the prior's, not the robot's experience).

    code = act_or_ask(p_success, tau=0.5, reachable=True, explored=True)
    REASONS[code]      # "confident" (act), "uncertain", "impossible", "unexplored" (ask)
    act_or_ask(p_mean, tau=0.5, lower=p_lower)   # "unsure" when p_mean clears tau, p_lower not
    act_or_ask(p, tau=0.5, seen_sure=False)      # "perception-uncertain": ask, whatever p
    asks(code)         # True unless confident

Every caller goes through :func:`act_or_ask`: the single decision (``likeme.decide``),
the batched one (``GoalModel.decide_all``), Table I and the figures. It works elementwise
on plain Python scalars (no numpy overhead for one decision) and on numpy arrays alike.
:func:`confident` is its ``confident`` case alone as a mask, for the planner's inner loop
(a test pins the two equal).

This is the seam for other decision policies. Model uncertainty (likeme.core.uncertainty.posterior)
passes the credible lower bound of the success as ``lower``: a decision whose mean clears
tau but whose bound does not is ``unsure`` (more trials would settle it), one whose mean
is below tau stays ``uncertain`` (a risky outcome). A finite-horizon planner whose
one-step case is this rule must agree with it there.

Perception's uncertainty comes first: when what the robot saw of the demonstration is
flagged uncertain (``seen_sure=False``: an object resting on a line between states, a carry
hidden in every frame; see ``likeme watch``), the goal it would infer rests on a reading
it does not trust, so it asks the person (``perception-uncertain``) before anything else,
rather than act confidently on what may be a wrong reading.
"""

from __future__ import annotations

from typing import overload

import numpy as np

__all__ = ["REASONS", "CONFIDENT", "UNCERTAIN", "IMPOSSIBLE", "UNEXPLORED", "UNSURE",
           "PERCEPTION_UNCERTAIN", "act_or_ask", "asks", "confident"]

#: Names of the reason codes, indexed by code.
REASONS = ("confident", "uncertain", "impossible", "unexplored", "unsure",
           "perception-uncertain")
CONFIDENT, UNCERTAIN, IMPOSSIBLE, UNEXPLORED, UNSURE, PERCEPTION_UNCERTAIN = range(6)


@overload
def act_or_ask(p_success: float, *, tau: float, reachable: bool = ..., explored: bool = ...,
               lower: float | None = ..., seen_sure: bool = ...) -> int: ...


@overload
def act_or_ask(p_success: np.ndarray, *, tau: float, reachable: bool | np.ndarray = ...,
               explored: bool | np.ndarray = ..., lower: float | np.ndarray | None = ...,
               seen_sure: bool | np.ndarray = ...) -> np.ndarray: ...


def act_or_ask(p_success: float | np.ndarray, *, tau: float,
               reachable: bool | np.ndarray = True,
               explored: bool | np.ndarray = True,
               lower: float | np.ndarray | None = None,
               seen_sure: bool | np.ndarray = True) -> int | np.ndarray:
    """The reason code (index into :data:`REASONS`) of acting on ``p_success``.

    p_success: predicted probability that the chosen action reaches the goal's target
        state, in [0, 1] (a scalar, or an array of any shape).
    tau: the threshold in [0, 1] (validate it first with ``likeme.core.check_tau``).
    reachable: some action of the robot's can reach the target (same shape, or scalar).
    explored: the chosen action was tried from the object's current state.
    lower: the success's lower credible bound (None: the paper's rule on ``p_success``).
    seen_sure: perception trusts what it saw of the demonstration (False: flagged
        uncertain).

    Returns ``impossible`` where not reachable, else ``unexplored`` where not explored,
    else ``confident`` (p_success >= tau: act) or ``uncertain`` (ask); with ``lower``,
    confident also needs lower >= tau, else ``unsure``. Scalars give an int; arrays an
    integer array of the broadcast shape. Where not ``seen_sure``: ``perception-uncertain``,
    before every other reason.
    """
    r, e = reachable, explored
    code = (1 - r) * IMPOSSIBLE + r * ((1 - e) * UNEXPLORED + e * (p_success < tau) * UNCERTAIN)
    if lower is not None:
        code = code + (code == CONFIDENT) * (lower < tau) * UNSURE
    if seen_sure is True:
        return code
    out = np.where(seen_sure, code, PERCEPTION_UNCERTAIN)
    return int(out) if out.ndim == 0 else out


def confident(p_success: np.ndarray, *, tau: float, reachable: np.ndarray,
              out: np.ndarray | None = None) -> np.ndarray:
    """Where :func:`act_or_ask` says ``confident`` (act) when the action was explored,
    with no lower bound and a trusted reading, as a bool array: ``reachable`` and not
    ``p_success < tau``. Three array operations instead of the reason code's dozen, for a
    caller that needs only whether the robot acts, many times (the planner's backward
    induction, every step). ``out``: a bool array to write into."""
    return np.logical_and(reachable, np.logical_not(np.less(p_success, tau)), out=out)


@overload
def asks(code: int) -> bool: ...


@overload
def asks(code: np.ndarray) -> np.ndarray: ...


def asks(code: int | np.ndarray) -> bool | np.ndarray:
    """Whether the robot asks the human (every reason but ``confident``), elementwise."""
    return code != CONFIDENT
