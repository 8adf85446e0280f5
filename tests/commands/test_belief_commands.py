"""--confidence and --prior through a real subprocess: infer, evaluate, imitate and
reproduce carry both numbers and the unsure / uncertain reasons; bad values are one line
naming the flag, exit 2."""

from __future__ import annotations

import json

import pytest

from likeme.core import Model, learn
from tests.commands.cli_run import likeme


@pytest.fixture(scope="module")
def unsure_model(tmp_path_factory):
    """Gambit's counts, but pear left->right pushed right only 3 times (3 of 3 succeed)."""
    gambit = learn("gambit")
    d = gambit.domain
    counts = gambit.counts.copy()
    k, s, a = d.index("kind", "pear"), d.index("state", "left"), d.index("action", "push_right")
    counts[k, s, a] = 0
    counts[k, s, a, d.index("state", "right")] = 3
    path = tmp_path_factory.mktemp("m") / "model.json"
    Model.from_counts(counts, d).save(path)
    return path


def test_infer_reports_unsure_with_both_numbers(unsure_model):
    base = ["infer", unsure_model, "--kind", "pear", "--from", "left", "--to", "right"]
    plain = json.loads(likeme(*base, "--json").stdout)
    assert plain["reason"] == "confident" and plain["p_success"] == 1.0
    js = json.loads(likeme(*base, "--prior", "1", "--confidence", "0.9", "--json").stdout)
    assert js["reason"] == "unsure" and js["ask_human"] and js["confidence"] == 0.9
    assert js["p_success"] == pytest.approx(4 / 6) and js["p_lower"] < 0.5
    text = likeme(*base, "--prior", "1", "--confidence", "0.9").stdout
    assert "unsure" in text and "more trials of push_right from left" in text
    risky = likeme("infer", unsure_model, "--kind", "pear", "--from", "right", "--to", "left",
                   "--prior", "1", "--confidence", "0.9").stdout
    assert "ask the human (uncertain" in risky


def test_evaluate_with_confidence_asks_more(unsure_model):
    plain = json.loads(likeme("evaluate", unsure_model, "--json").stdout)
    sure = json.loads(likeme("evaluate", unsure_model, "--json", "--prior", "1",
                             "--confidence", "0.9").stdout)
    assert plain["confidence"] is None and plain["prior"] == 0
    assert sure["confidence"] == 0.9 and sure["prior"] == 1
    # the unsure pear left->right is now handed to the human (success 1 when interactive)
    assert sure["rates"]["pear"]["place"]["interactive"] > sure["rates"]["pear"]["place"][
        "goal_based"]


@pytest.mark.parametrize(("command", "flag", "value", "match"), [
    ("infer", "--confidence", "1", "--confidence must be strictly between 0 and 1"),
    ("evaluate", "--prior", "-0.5", "--prior must be a finite number >= 0"),
    ("imitate", "--confidence", "high", "--confidence must be a number in (0, 1)"),
    ("reproduce", "--confidence", "0", "--confidence must be strictly between 0 and 1")])
def test_bad_flag_is_one_line_naming_it(unsure_model, command, flag, value, match):
    args = {"infer": [unsure_model, "--kind", "pear", "--from", "left", "--to", "right"],
            "evaluate": [unsure_model], "imitate": [unsure_model],
            "reproduce": ["--model", unsure_model, "--out", "unused"]}[command]
    proc = likeme(command, *args, flag, value)
    assert proc.returncode == 2 and proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and match in lines[0], proc.stderr


def test_prior_eb_is_the_fitted_pseudo_count(unsure_model):
    from likeme.core import load_model
    from likeme.core.learning.empirical_bayes import fit_prior

    js = json.loads(likeme("evaluate", unsure_model, "--json", "--prior", "eb").stdout)
    assert js["prior"] == pytest.approx(fit_prior(load_model(unsure_model).counts))
    assert 0 < js["prior"] < 100


def test_prior_aimed_is_accepted_and_recorded(unsure_model):
    js = json.loads(likeme("evaluate", unsure_model, "--json", "--prior", "aimed").stdout)
    assert js["prior"] == "aimed"
