"""Reproduce, the report, Table I and the figures' labels on a domain of other names
(tests/domains/lab.toml: states near/far/floor, skills carry/nudge, motions lift/slide,
kinds cup/box), with the scripted robot and real perception, on reduced sizes."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from likeme.core import Domain, DomainError, check_mimic
from likeme.experiments import ReproduceSettings, paper_table, reproduce
from likeme.experiments.figures import letters, short_labels
from likeme.loops.explore import RobotFactory
from likeme.spec import load_domain

LAB = Path(__file__).parents[1] / "domains" / "lab.toml"
ROBOT = "likeme.testing:ScriptedRobot"
#: Words of the paper's domain and robot that must not appear in another domain's output.
PAPER_WORDS = ("place", "push", "pear", "lemon", "chicken", "left", "right", "off_table",
               "Gambit", "simulator")


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    out = tmp_path_factory.mktemp("lab")
    return out, reproduce(out=out, robot=RobotFactory(ROBOT, domain=LAB),
                          settings=ReproduceSettings(trials=2, executions=1, seed=3))


def _words(text: str) -> set[str]:
    return set(re.findall(r"[A-Za-z_]+", text))


@pytest.mark.slow
def test_reproduce_names_the_lab_robot_domain_and_its_motions(lab):
    out, result = lab
    md = (out / "table1.md").read_text()
    assert "**Lift Demonstration**" in md and "**Slide Demonstration**" in md
    assert "| Cup |" in md and "| Box |" in md
    assert f"on {ROBOT}" in md and "Domain: A test lab" in md
    assert not _words(md) & set(PAPER_WORDS), _words(md) & set(PAPER_WORDS)
    rows = [line for line in md.splitlines() if line.startswith("| C") or line.startswith("| B")]
    assert len(rows) == 4 and all(line.count(" / ") == 3 for line in rows)  # no paper column
    data = json.loads((out / "table1.json").read_text())
    assert set(data["predicted"]) == {"cup", "box"}
    assert all(set(r) == {"lift", "slide"} for r in data["predicted"].values())
    html = (out / "report.html").read_text()
    assert f"on {ROBOT} (A test lab" in html and "lift demonstration" in html
    assert not _words(html) & {"Gambit", "simulator", "place", "push", "pear"}
    assert "Paper" not in html and "Predicted vs paper" not in html
    assert result.executed is not None and result.executed.runs > 0


def test_figure_labels_come_from_the_domain_and_stay_the_papers_on_its_domain():
    lab = load_domain(LAB).domain
    assert short_labels(lab) == {"put_near": "LN", "put_far": "LF", "put_floor": "LL",
                                 "nudge_near": "SN", "nudge_far": "SF", "nudge_floor": "SL"}
    assert letters(lab.states) == {"near": "N", "far": "F", "floor": "L"}
    paper = Domain.default()
    assert short_labels(paper) == {"place_left": "PL", "place_right": "PR",
                                   "place_off_table": "PO", "push_left": "UL",
                                   "push_right": "UR", "push_off_table": "UO"}
    clash = Domain(states=["a1", "a2"], actions=["go_a1", "go_a2"], kinds=["k"])
    assert short_labels(clash) == {"go_a1": "GA", "go_a2": "G2"}  # still unique


def test_the_papers_table_is_data_tied_to_the_papers_domain():
    assert paper_table(Domain.default()) is not None
    assert paper_table(load_domain(LAB).domain) is None
    table = paper_table()
    assert table.robot == "Gambit" and table.rates["pear"]["push"]["interactive"] == 0.725


def test_reproduce_refuses_an_unmimicked_motion_before_any_robot_work(tmp_path):
    text = LAB.read_text().replace('[actions.nudge_floor]\nskill = "nudge"\ntarget = "floor"\n',
                                   "")
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    with pytest.raises(DomainError, match=r"motion 'slide' toward 'floor'.*\[mimic\.slide\]"):
        reproduce(out=tmp_path / "out", robot=RobotFactory(ROBOT, domain=bad),
                  settings=ReproduceSettings(trials=1, executions=1))
    assert not (tmp_path / "out").exists()
    fixed = tmp_path / "fixed.toml"
    fixed.write_text(text + '\n[mimic.slide]\nfloor = "put_floor"\n')
    spec = load_domain(fixed)
    check_mimic(spec.domain)   # the one entry fixes it, the rest stay the defaults
    assert spec.domain.mimic(motion="slide", final="floor") == "put_floor"
    assert spec.domain.mimic(motion="slide", final="far") == "nudge_far"
