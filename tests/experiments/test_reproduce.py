"""Reproduction end to end on reduced sizes: one kind, two trials, one execution, with the
real simulator and perception."""

from __future__ import annotations

import json

import numpy as np
import pytest
from matplotlib.image import imread

from likeme.core import decide, demonstrations, evaluate, learn
from likeme.experiments import ReproduceSettings, StudySettings, paper_table, reproduce

pytestmark = pytest.mark.slow  # one shared reproduce run

APPROACHES = ("trajectory", "goal_based", "interactive")
SMALL = ReproduceSettings(kinds=["chicken"], trials=2, executions=1, seed=4)


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    return out, reproduce(out=out, settings=SMALL, studies=StudySettings(trials=2, seeds=2))


def _non_trivial(path):
    img = imread(path)
    assert img.ndim == 3 and img.shape[0] > 200 and img.shape[1] > 300
    pixels = img[..., :3].reshape(-1, 3)
    ink = np.mean(np.any(pixels < 0.9, axis=1))
    colours = len(np.unique((pixels * 255).astype(np.uint8), axis=0))
    assert ink > 0.03 and colours > 20, (path, ink, colours)


def test_files_exist_and_figures_are_real_pictures(small):
    out, result = small
    for name in ("fig5.png", "fig6.png", "table1.json", "table1.md", "report.html",
                 "explore.jsonl", "model.json", "runs.jsonl"):
        assert (out / name).stat().st_size > 0, name
    _non_trivial(out / "fig5.png")
    _non_trivial(out / "fig6.png")
    _non_trivial(out / "calibration.png")
    _non_trivial(out / "exploration.png")
    html = (out / "report.html").read_text()
    assert "<img src=calibration.png>" in html and "ECE = " in html
    assert "a perfectly calibrated predictor with these runs shows" in html  # noise floor
    assert "<img src=exploration.png>" in html and "| 24 |" in (out / "exploration.md").read_text()
    bank = [json.loads(line) for line in (out / "study-bank.jsonl").read_text().splitlines()][1:]
    assert len(bank) == 24 and {r["kind"] for r in bank} == {"chicken"}
    assert "<img src=fig5.png>" in html and "<img src=fig6.png>" in html
    printed = paper_table().rates["chicken"]["place"]["goal_based"]
    assert "Paper" in html and f"{printed:.3f}" in html
    assert "Where and why they differ" in html
    strips = sorted((out / "strips").glob("*.png"))
    assert [p.name for p in strips] == [f"demo{n:02d}.png" for n in range(8)]
    assert "<h2>What the robot saw</h2>" in html
    for path in strips:  # one strip a demonstration: the report shows each, a sane size
        assert f"<img src='strips/{path.name}'" in html
        assert 10_000 < path.stat().st_size < 200_000
        img = imread(path)
        assert img.shape[1] > 3 * img.shape[0] and img[..., :3].std() > 0.05


def test_table_has_every_cell_predicted_and_executed(small):
    out, result = small
    table = json.loads((out / "table1.json").read_text())
    assert table["tau"] == 0.5 and table["trials"] == 2 and table["executions"] == 1
    for which in ("predicted", "executed"):
        for motion in ("place", "push"):
            cell = table[which]["chicken"][motion]
            assert set(cell) == set(APPROACHES)
            assert all(0.0 <= cell[a] <= 1.0 for a in APPROACHES)
    expected = evaluate(result.model)["chicken"]
    for motion in ("place", "push"):
        for a in APPROACHES:
            assert table["predicted"]["chicken"][motion][a] == pytest.approx(
                expected[motion][a], abs=1e-4)
    md = (out / "table1.md").read_text()
    rows = [line for line in md.splitlines() if line.startswith("| Chicken |")]
    assert len(rows) == 2 and all(row.count(" / ") == 6 for row in rows)


def test_executions_follow_the_decisions(small):
    _, result = small
    ex = result.executed
    assert len(ex.demos) == 8 and ex.runs > 8
    gambit = learn("gambit")  # the paper's model: its Fig. 6(a) infers every goal right
    assert {(d.initial, d.final, d.motion) for d in ex.demos} == {
        (i, f, m) for i, f in demonstrations(gambit.domain) for m in gambit.domain.motions}
    for d in ex.demos:
        dec, s = d.decision, d.seen
        # the simulator's every demonstration is read right, surely (a lost object settled
        # by the robot's look afterwards), and the paper's model infers its goal
        assert (s.initial, s.final, s.motion) == (d.initial, d.final, d.motion), d
        assert not s.uncertain, s
        assert gambit.domain.goals[decide(gambit, kind=d.kind, initial=s.initial,
                                          final=s.final).goal] == d.final
        assert dec.ask_human == (dec.action is None or dec.p_success < dec.tau)
        if not dec.ask_human:  # interactive runs exactly what goal-based runs
            assert d.rates["interactive"] == d.rates["goal_based"]
        assert d.rates["goal_based"] in (0.0, 1.0)  # one execution each


def test_second_run_reuses_everything(small):
    out, first = small
    again = reproduce(out=out, settings=SMALL)
    assert again.explored.ran == 0 and again.executed.runs == 0
    assert again.executed.rates == first.executed.rates
    assert again.predicted == first.predicted
