"""No code depends on a name: the four-region domain with every state, action and kind
renamed gives the same simulator trials, perception and decisions, bit for bit."""
# ruff: noqa: E402  (MUJOCO_GL must be chosen before mujoco is imported)

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import tomllib
from pathlib import Path

import numpy as np
import pytest

from likeme.core import Model, decide
from likeme.perception import Background, detect
from likeme.spec import parse_domain
from likeme.world import Tabletop

FOUR = Path(__file__).resolve().parents[2] / "examples" / "domains" / "four-regions.toml"
STATES = {"left": "port", "centre": "s-2", "right": "Zz", "off_table": "floor"}
ACTIONS = {"place_left": "a0", "place_centre": "grab middle", "place_right": "x",
           "place_off_table": "y", "push_left": "p1", "push_centre": "nudge",
           "push_right": "b", "push_off_table": "shove"}
KINDS = {"pear": "p", "lemon": "citrus", "chicken": "toy", "mug": "cup"}
TRIALS = [("mug", "left", "push_right", 3), ("mug", "centre", "place_left", 4),
          ("lemon", "right", "push_off_table", 5)]


def _renamed() -> dict:
    d = tomllib.loads(FOUR.read_text())
    d["states"] = [STATES[s] for s in d["states"]]
    d["start_states"] = [STATES[s] for s in d["start_states"]]
    d["regions"] = {STATES[s]: r for s, r in d["regions"].items()}
    d["actions"] = {ACTIONS[a]: {**spec, "target": STATES[spec["target"]]}
                    for a, spec in d["actions"].items()}
    d["kinds"] = {KINDS[k]: spec for k, spec in d["kinds"].items()}
    d["scene"] = {"lay_with": [ACTIONS[a] for a in d["scene"]["lay_with"]]}
    return d


@pytest.fixture(scope="module")
def runs():
    out = []
    for spec in (parse_domain(tomllib.loads(FOUR.read_text()), where=str(FOUR)),
                 parse_domain(_renamed(), where="renamed")):
        table = Tabletop(domain=spec)
        rename = (lambda n, m: n) if spec.source != "renamed" else (lambda n, m: m[n])
        trials = []
        for kind, state, action, seed in TRIALS:
            table.reset({"o": (rename(kind, KINDS), rename(state, STATES))}, seed=seed)
            background = Background.from_frames([table.observe_background()])
            seen = detect(table.observe(), camera=table.camera, background=background,
                          domain=spec)[0].state
            outcome = table.act("o", rename(action, ACTIONS))
            trials.append((seen, outcome, table.data.qpos.copy(), rename))
        table.close()
        out.append((spec, trials))
    return out


@pytest.mark.slow
def test_the_same_trials_bit_for_bit(runs):
    (_, plain), (_, renamed) = runs
    for (seen_a, a, qpos_a, _), (seen_b, b, qpos_b, _) in zip(plain, renamed, strict=True):
        assert STATES[seen_a] == seen_b
        assert STATES[a.final_state] == b.final_state
        assert (a.completed, a.reason, a.sim_seconds) == (b.completed, b.reason, b.sim_seconds)
        assert np.array_equal(qpos_a, qpos_b)


def test_the_same_model_and_decisions(runs):
    models = []
    for spec, trials in runs:
        dom = spec.domain
        counts = np.zeros(dom.shape, dtype=np.int64)
        for (kind, state, action, _), (_, outcome, _, rename) in zip(TRIALS, trials,
                                                                    strict=True):
            final = outcome.final_state
            counts[dom.index("kind", rename(kind, KINDS)), dom.index("state", rename(
                state, STATES)), dom.index("action", rename(action, ACTIONS)),
                dom.index("state", final)] += 1
        models.append(Model.from_counts(counts, dom))
    plain, renamed = models
    assert np.array_equal(plain.counts, renamed.counts)
    for kind in KINDS:
        for start in ("left", "centre"):
            for goal in STATES:
                a = decide(plain, kind=kind, initial=start, final=goal)
                b = decide(renamed, kind=KINDS[kind], initial=STATES[start], final=STATES[goal])
                assert ACTIONS.get(a.action, a.action) == b.action
                assert (a.p_success, a.reason) == (b.p_success, b.reason)
                assert list(a.goal_posterior.values()) == list(b.goal_posterior.values())
