"""A model learned from the lab robot's own exploration matches the robot's true
probabilities within sampling noise: every cell within Z_BOUND binomial standard
deviations of its expected count, cells the robot never produces never seen, and
Pearson's chi-square over all rows above P_MIN -- at a fixed seed."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import chi2

import likeme
from examples.lab_robot import LabRobot
from likeme.loops.explore import ExecutorSettings, ExploreSettings, RobotFactory, explore

#: Trials per kind, start state and action: 2 x 4 x 10 x 30 = 2400 trials.
TRIALS = 30
#: Per-cell margin [standard deviations]: with at most 400 cells, a family-wise chance
#: below 0.3 % that a correct model's counts cross it (Bonferroni, normal tails).
Z_BOUND = 4.5
#: Continuity allowance [trials] for small expected counts.
SLACK = 1.0
#: Lowest chi-square p-value a correct model's counts give but one time in a thousand.
P_MIN = 1e-3


@pytest.mark.slow
def test_the_learned_model_matches_the_true_probabilities(tmp_path):
    log = tmp_path / "lab.jsonl"
    result = explore(RobotFactory("examples.lab_robot:make"),
                     settings=ExploreSettings(log=log, trials=TRIALS, seed=0),
                     executor=ExecutorSettings(workers=2))
    assert result.ran == 2 * 4 * 10 * TRIALS and result.n_disagreements == 0
    model = likeme.learn(log)
    robot = LabRobot()
    dom = robot.domain.domain
    assert model.domain == dom
    rows = [dom.index("state", s) for s in dom.start_states]
    counts = model.counts[:, rows].astype(float)          # (K, 4, A, S)
    truth = robot.probabilities[:, rows]
    n = counts.sum(axis=-1, keepdims=True)
    assert np.all(n == TRIALS)
    expected = n * truth
    never = truth == 0
    assert np.all(counts[never] == 0), "an outcome the robot never produces was seen"
    sd = np.sqrt(n * truth * (1 - truth))
    off = np.abs(counts - expected) - (Z_BOUND * sd + SLACK)
    worst = np.unravel_index(np.argmax(off), off.shape)
    assert off.max() <= 0, f"cell {worst}: {counts[worst]} seen, {expected[worst]:.1f} expected"
    live = ~never
    stat = float(np.sum((counts[live] - expected[live]) ** 2 / expected[live]))
    df = int(live.sum() - np.count_nonzero(live.any(axis=-1)))
    assert chi2.sf(stat, df) > P_MIN, (stat, df)
