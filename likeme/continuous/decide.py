"""Act or ask, precisely: the action and parameters most likely to put the object at the goal.

From the robot's own object position x_r (which may differ from where the person's object
started), for each parameterised action a of the kind the success is

    p(a, θ) = P(|X_f - g| < r | x_r, a, θ)      (the self-model's disc integral)

aimed at the goal posterior's local mean around its mode (``GoalPosterior.aim_``: with a
tolerance the posterior has a flat top of about the tolerance's size around x_f, on which
the most probable point alone is ill-determined; the global mean would be pulled by a
broad, poorly known mode), searched over each action's range: a
scrambled Sobol pass of ``N_SEARCH`` points, then ``N_REFINE`` points in a box of one
pass spacing around the best, twice. The best
(a, θ) is chosen (near-ties: the one aimed nearest the goal, ``TIE``; then domain order);
its success goes to the project's one act-or-ask
rule (``likeme.core.decisions.act_or_ask``): ``unexplored`` when the estimate rests on fewer than
``MIN_TRIALS`` nearby trials (the mode model's effective count), ``impossible`` when the
goal lies in a region the domain marks unreachable, else act when p >= tau. The
uncertainty is a Jeffreys interval of p on that effective count (``LEVEL``). When even the
best success is below ``HOPELESS`` the same search picks, instead, the (a, θ) whose
outcome lands nearest the goal in expectation (an end off the table missing by the
table's extent): the robot then asks, and what it would do lands as near as it can.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.special import betaincinv

from likeme.base.errors import UnknownNameError
from likeme.continuous.boxes import N_COARSE, sobol_unit
from likeme.continuous.goals import GOAL_TOLERANCE, GoalPosterior, infer_place
from likeme.continuous.model import ActionModel, Prediction
from likeme.continuous.store import ContinuousModel, as_point
from likeme.core.decisions.act_or_ask import REASONS, act_or_ask, asks

__all__ = ["Choice", "PlaceDecision", "choose", "decide_place", "N_SEARCH", "N_REFINE",
           "MIN_TRIALS", "LEVEL", "HOPELESS"]

#: Sobol points of the first search over an action's whole range [count]: the goal
#: inference's coarse pass (``boxes.N_COARSE``, seed 0), whose prediction from the same
#: start the search reuses.
N_SEARCH = N_COARSE
#: Sobol points of each refinement around the best [count].
N_REFINE = 256
#: Fewer effective nearby trials than this: the success is the prior's, "unexplored".
MIN_TRIALS = 1.0
#: Among parameters of about equal success, the one whose outcome lands nearest the goal:
#: a miss of one tolerance costs this much success [probability]. (Many parameters reach a
#: goal almost surely; the robot should still aim at its centre.)
TIE = 0.01
#: Below this best predicted success no action reaches the goal's tolerance
#: [probability]: the robot (which then asks) picks the action whose outcome lands nearest
#: the goal in expectation, so that what it does if it must act misses by the least.
#: (The success's own argmax is arbitrary there: a shove off the table and a near miss
#: are both "0.01".)
HOPELESS = 0.05
#: Central credibility of the success interval [probability].
LEVEL = 0.9
#: Inputs of highest success bound whose success is integrated first [count]: the best
#: of them decides which others can still win.
PROBE = 8


@dataclass(frozen=True)
class Choice:
    """action, params (name -> value), p_success, p_interval (low, high), n_trials (the
    effective count the mode estimate rests on)."""

    action: str
    params: dict[str, float]
    p_success: float
    p_interval: tuple[float, float]
    n_trials: float


@dataclass(frozen=True)
class PlaceDecision:
    """goal: the posterior over goal points; choice: the best action; ask_human; reason
    (one of ``likeme.core.decisions.act_or_ask.REASONS``)."""

    goal: GoalPosterior
    choice: Choice
    ask_human: bool
    reason: str


def _search(m: ActionModel, start: np.ndarray, goal: np.ndarray, tolerance: float,
            first: Prediction | None = None, *, far2: float | None = None
            ) -> tuple[np.ndarray, float, float, float]:
    """(best params (P,), its success, its effective trial count, its score) of one
    action: the best success (``_best``), or with ``far2`` the nearest expected miss
    (``_nearest``; the score is minus the miss [m^2]); ``first``: the prediction at the
    first pass's points from ``start``, if known."""
    d = len(m.names_)
    lo, hi = np.zeros(d), np.ones(d)
    u = sobol_unit(N_SEARCH, d, 0)
    best_u, best_p, best_s = u[0], -1.0, -np.inf
    for seed in (5, 6, None):
        # the first pass's points are the same from every start: its GPs remember them
        pred = first if first is not None else m.predict(
            start, m.low_ + u * (m.high_ - m.low_), remember=seed == 5)
        first = None
        if far2 is None:
            j, p_j = _best(m, pred, goal, tolerance)
            s_j = p_j
        else:
            j, s_j = _nearest(pred, goal, far2)
            p_j = float(m.p_near(pred, goal[None, :], tolerance, rows=np.array([j]))[j])
        if s_j > best_s:
            best_u, best_p, best_s = u[j], p_j, s_j
        if seed is None:
            break
        half = (hi - lo) * len(u) ** (-1.0 / d)
        lo, hi = np.clip(best_u - half, 0, 1), np.clip(best_u + half, 0, 1)
        u = lo + sobol_unit(N_REFINE, d, seed) * (hi - lo)
    best = m.low_ + best_u * (m.high_ - m.low_)
    return best, best_p, float(m.n_eff(start, best)[0]), best_s


def _best(m: ActionModel, pred: Prediction, goal: np.ndarray, tolerance: float
          ) -> tuple[int, float]:
    """The input of highest success less the miss's cost (``TIE``; ties: the first) and
    its success, exactly: the success is integrated only where its upper bound
    (``ActionModel.p_bound``) reaches the best of the ``PROBE`` inputs of highest bound,
    and once per input."""
    cost = TIE * _miss(pred, goal) / tolerance ** 2
    bound = m.p_bound(pred, goal, tolerance) - cost
    probe = np.argsort(-bound, kind="stable")[:PROBE]
    p = m.p_near(pred, goal[None, :], tolerance, rows=probe)
    best = float(np.max(p[probe] - cost[probe]))
    rows = np.flatnonzero(bound >= best)
    rest = np.setdiff1d(rows, probe)          # each input's success is its own
    if len(rest):
        p[rest] = m.p_near(pred, goal[None, :], tolerance, rows=rest)[rest]
    score = np.full(len(p), -np.inf)
    score[rows] = p[rows] - cost[rows]
    j = int(np.argmax(score))
    return j, float(p[j])


def _miss(pred, goal: np.ndarray) -> np.ndarray:
    """(Q,) the squared distance [m^2] of the likely outcomes' means from the goal
    (modes with positions, weighted by their probability)."""
    w = np.where(np.isfinite(pred.mean[..., 0]), pred.p_modes, 0.0)
    d2 = np.nan_to_num((pred.mean[..., 0] - goal[0]) ** 2 + (pred.mean[..., 1] - goal[1]) ** 2,
                       nan=0.0)
    wd2, total = w[:, 0] * d2[:, 0], w[:, 0]
    for m in range(1, w.shape[1]):   # numpy's reductions over a few columns are slow
        wd2, total = wd2 + w[:, m] * d2[:, m], total + w[:, m]
    return wd2 / np.maximum(total, 1e-12)


def _nearest(pred: Prediction, goal: np.ndarray, far2: float) -> tuple[int, float]:
    """The input whose outcome lands nearest ``goal`` in expectation and minus its
    expected squared miss [m^2]: each mode's ``|mean - goal|^2 + var_x + var_y``, weighted
    by its probability; a mode without positions (off the table) misses by ``far2``."""
    d2 = ((pred.mean[..., 0] - goal[0]) ** 2 + (pred.mean[..., 1] - goal[1]) ** 2
          + pred.var[..., 0] + pred.var[..., 1])
    miss = np.sum(pred.p_modes * np.where(np.isfinite(d2), d2, far2), axis=1)
    j = int(np.argmin(miss))
    return j, -float(miss[j])


def _interval(p: float, n: float) -> tuple[float, float]:
    a, b = p * n + 0.5, (1 - p) * n + 0.5
    tail = (1 - LEVEL) / 2
    return float(betaincinv(a, b, tail)), float(betaincinv(a, b, 1 - tail))


def choose(model: ContinuousModel, *, kind: str, start: np.ndarray, goal: np.ndarray,
           tolerance: float = GOAL_TOLERANCE, actions: Sequence[str] | None = None,
           coarse: dict[str, Prediction] | None = None) -> Choice:
    """The action and parameters of highest predicted success of putting the ``kind``
    object at ``start`` (2,) [m] within ``tolerance`` of ``goal`` (2,) [m]; ``actions``:
    only these (default all the kind's parameterised actions); ``coarse``: action ->
    the goal inference's coarse pass from this same start (``infer_place``'s
    ``coarse_out``), reused as the search's first pass."""
    start, goal = as_point(start, name="start"), as_point(goal, name="goal")
    own = [m for m in model.for_kind(kind) if actions is None or m.action in actions]
    if not own:
        raise UnknownNameError("kind with a continuous model", kind,
                               sorted({k for k, _ in model.actions_}), where="choose")
    best = _choose(own, start, goal, tolerance, coarse or {}, None)
    if best.p_success < HOPELESS:
        lo_x, hi_x, lo_y, hi_y = model.spec.geometry.bounds()
        best = _choose(own, start, goal, tolerance, coarse or {},
                       (hi_x - lo_x) ** 2 + (hi_y - lo_y) ** 2)
    return best


def _choose(own: list[ActionModel], start: np.ndarray, goal: np.ndarray, tolerance: float,
            coarse: dict[str, Prediction], far2: float | None) -> Choice:
    """The best of ``own``'s searches (``_search``): of highest score, ties: the first."""
    best: Choice | None = None
    best_s = -np.inf
    for m in own:
        theta, p, n, score = _search(m, start, goal, tolerance, coarse.get(m.action),
                                     far2=far2)
        if best is None or score > best_s:
            params = {k: round(float(v), 6) for k, v in zip(m.names_, theta, strict=True)}
            best, best_s = Choice(m.action, params, p, _interval(p, n), n), score
    assert best is not None
    return best


def decide_place(model: ContinuousModel, *, kind: str, start: np.ndarray, end: np.ndarray,
                 robot_start: np.ndarray | None = None, tolerance: float = GOAL_TOLERANCE,
                 tau: float = 0.5) -> PlaceDecision:
    """Infer the goal of a demonstration from ``start`` to ``end`` and decide, from the
    robot's own object at ``robot_start`` (default: ``start``): act or ask."""
    coarse: dict[str, Prediction] = {}
    goal = infer_place(model, kind=kind, start=start, end=end, tolerance=tolerance,
                       coarse_out=coarse)
    own = as_point(start if robot_start is None else robot_start, name="robot_start")
    same = np.array_equal(own, np.asarray(start, float))
    aim = goal.aim_
    choice = choose(model, kind=kind, start=own, goal=aim, tolerance=tolerance,
                    coarse=coarse if same else None)
    spec = model.spec
    reachable = spec.regions[spec.state_of(aim)].reachable if spec.regions else True
    code = int(act_or_ask(choice.p_success, tau=tau, reachable=bool(reachable),
                          explored=choice.n_trials >= MIN_TRIALS))
    return PlaceDecision(goal, choice, bool(asks(code)), REASONS[code])
