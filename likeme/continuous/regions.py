"""The continuous model integrated over the domain's regions: the count model's special case.

For a kind, a parameterised action a and a start state s, exploration drew the start
from s's region (its spawn area) and the parameters uniformly from a's ranges; the
discrete model counts where the object ended. The continuous model's answer to the same
question is

    P(X_f = s' | s, a) = E_{x_i ~ spawn(s), θ ~ U(ranges)} [ sum_m P(m | x_i, θ) P(s' | m, x_i, θ) ]

with P(s' | m, ...) the mass of the mode's Gaussian in region s' given that it ended on
the table (Monte Carlo: ``DRAWS`` end points per input, classified by the domain's
regions, those off the table dropped: a mode with positions is one seen on the table) and
the mode ``left_table`` ending where its trials did (their recorded next states). The
expectation is over ``STARTS`` seeded start and parameter draws. A test holds it to the
count model learned from the same log within sampling noise.
"""

from __future__ import annotations

import numpy as np

from likeme.continuous.model import ActionModel
from likeme.continuous.store import ContinuousModel
from likeme.continuous.trials import LEFT_TABLE

__all__ = ["region_table", "STARTS", "DRAWS"]

#: Start and parameter draws per (kind, action, start state) [count].
STARTS = 512
#: End-point draws per mode and input [count].
DRAWS = 32


def _left(m: ActionModel, states: tuple[str, ...]) -> np.ndarray:
    """(S,) where the model's ``left_table`` trials ended (their recorded states)."""
    t = m.trials_
    ends = [n for mode, n in zip(t.modes, t.next_states, strict=True) if mode == LEFT_TABLE]
    out = np.array([ends.count(s) for s in states], dtype=float)
    return out / max(out.sum(), 1.0)


def _nearest(m: ActionModel, mean: np.ndarray, spec, on: np.ndarray) -> np.ndarray:
    """(Q, S) one-hot of the on-table state nearest each mean (all draws fell off)."""
    radius = spec.geometry.radius
    inside = mean * np.minimum(1.0, 0.999 * radius / np.maximum(np.hypot(*mean.T), 1e-12))[:, None]
    index = np.asarray(spec.state_index(inside))
    out = (index[:, None] == np.arange(len(on))).astype(float)
    out[:, ~on] = 0.0
    return out


def _row(model: ContinuousModel, m: ActionModel, state: str,
         rng: np.random.Generator) -> np.ndarray:
    spec = model.spec
    states = spec.domain.states
    start = np.array([spec.regions[state].sample(rng) for _ in range(STARTS)], dtype=float)
    params = m.low_ + rng.random((STARTS, len(m.names_))) * (m.high_ - m.low_)
    pred = m.predict(start, params)
    row = np.zeros(len(states))
    on = np.array([spec.regions[s].on_table for s in states])
    for k, mode in enumerate(m.modes_.modes_):
        weight = pred.p_modes[:, k]
        if mode == LEFT_TABLE:
            row += weight.sum() * _left(m, states)
            continue
        draws = pred.mean[:, k, None, :] + np.sqrt(pred.var[:, k, None, :]) * rng.standard_normal(
            (STARTS, DRAWS, 2))
        index = np.asarray(spec.state_index(draws.reshape(-1, 2))).reshape(STARTS, DRAWS)
        hits = (index[:, :, None] == np.arange(len(states))).astype(float)
        hits[:, :, ~on] = 0.0                       # a mode with positions ended on the table
        hits = hits.sum(axis=1)
        total = hits.sum(axis=1, keepdims=True)
        row += weight @ np.where(total > 0, hits / np.where(total > 0, total, 1.0),
                                 _nearest(m, pred.mean[:, k], spec, on))
    return row / STARTS


def region_table(model: ContinuousModel, *, seed: int = 0
                 ) -> dict[tuple[str, str], dict[str, np.ndarray]]:
    """(kind, action) -> start state -> (S,) P(next state) over the domain's states, for
    every start state the action's trials started from."""
    out: dict[tuple[str, str], dict[str, np.ndarray]] = {}
    for key, m in model.actions_.items():
        starts = tuple(dict.fromkeys(m.trials_.states))
        out[key] = {s: _row(model, m, s, np.random.default_rng([seed, i]))
                    for i, s in enumerate(starts)}
    return out
