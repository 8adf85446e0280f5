"""The report's "Put it where I put it" section, from the experiment's summary."""

from __future__ import annotations

import json

from likeme.experiments.continuous import Trial
from likeme.experiments.continuous_html import RESULTS, continuous_html, section_if_ran
from likeme.experiments.continuous_report import summarise


def _summary() -> dict:
    trials = [Trial("pear", "place", (0.1, 0.2), {"continuous": e, "region": 0.2, "copy": 0.3},
                    {"continuous": p}, asked=p < 0.5)
              for e, p in ((0.01, 0.9), (0.05, 0.8), (0.02, 0.4), (0.015, 0.95))]
    s = summarise(trials, tolerance=0.03)
    s.update(learning_curve=[{"trials": 10, "median_cm": 2.5}], beats_both={"pear/place": True},
             demos=4, trials=40, tolerance=0.03, tau=0.5, seed=3, robot="ScriptedRobot")
    return s


def test_the_section_shows_the_tables_and_figures() -> None:
    s = _summary()
    page = continuous_html(s)
    assert page.startswith("<h2>Put it where I put it</h2>")
    assert "continuous_reliability.png" in page and "continuous_learning.png" in page
    assert f"{s['ece']:.4f}" in page and "1 of 1 (kind, motion) cells" in page
    assert page.count("<tr>") == 1 + 3 + 1 + 1 + 1 + 1     # headers and rows of 3 tables
    assert "1.75</td>" in page          # the continuous model's median error [cm]
    f = s["ece_floor"]
    assert 0 < f["mean"] < f["upper"] and 0 <= f["p_value"] <= 1
    assert ("perfectly calibrated predictor making these predictions has ECE "
            f"{f['mean']:.4f}") in page
    assert len(s["predictions"]) == 4
    c = s["cells_within_chance"]  # one cell of 4 runs predicted 0.9, 0.8, 0.4, 0.95
    assert 0 < c["every"] <= 1 and c["expected"] == round(c["every"], 2)  # one cell
    assert (f"every cell within with probability {c['every']:.2f}") in page


def test_a_summary_from_before_the_cells_chance_still_shows() -> None:
    s = _summary()
    del s["cells_within_chance"]
    assert "Within two standard errors in 1 of 1 cells; expected" in continuous_html(s)


def test_the_section_appears_only_where_the_experiment_ran(tmp_path) -> None:
    assert section_if_ran(tmp_path) is None
    (tmp_path / RESULTS).write_text(json.dumps(_summary()))
    assert section_if_ran(tmp_path) == continuous_html(_summary())
