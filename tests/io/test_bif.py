"""BIF / XMLBIF export: pgmpy (and pyAgrum) read the file back, and its posteriors equal
likeme's exact ones, on the paper's data and on random domains with unexplored rows."""

from __future__ import annotations

import subprocess
import sys
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from likeme.core import DataError, Domain, Model, learn
from likeme.io.formats import export_network, network_text
from likeme.io.network import NO_ACTION, UNEXPLORED
from tests.core.core_strategies import models as random_models

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from pgmpy.inference import VariableElimination
    from pgmpy.readwrite import BIFReader, XMLBIFReader


def _read(text: str, fmt: str):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        reader = BIFReader(string=text) if fmt == "bif" else XMLBIFReader(string=text)
        bn = reader.get_model()
    bn.check_model()
    return bn


def _q(engine, var, evidence, states):
    """pgmpy's posterior of ``var`` as an array in ``states`` order."""
    f = engine.query([var], evidence=evidence, show_progress=False)
    names = f.state_names[var]
    return np.array([f.values[names.index(s)] for s in states])


def _agree(model: Model, bn) -> int:
    """Compare every posterior likeme computes with pgmpy's on ``bn``; returns how many
    queries were compared."""
    d, gm, tm = model.domain, model.goals, model.transitions
    ve = VariableElimination(bn)
    n = 0
    for k, kind in enumerate(d.kinds):
        for i, initial in enumerate(d.states):
            for a, action in enumerate(d.actions):
                if tm.explored_[k, i, a] or model.prior > 0:
                    got = _q(ve, "final", {"kind": kind, "initial": initial, "action": action},
                             d.states)
                    np.testing.assert_allclose(got, tm.probs_[k, i, a], rtol=0, atol=1e-12)
                    n += 1
            for g, goal in enumerate(d.goal_names):
                if gm.reachable_[k, i, g]:
                    got = _q(ve, "action", {"kind": kind, "initial": initial, "goal": goal},
                             d.actions)
                    np.testing.assert_allclose(got, gm.action_given_goal_[k, i, g], atol=1e-12)
                    n += 1
            for f, final in enumerate(d.states):
                lik = gm.goal_likelihood(k, i, f)
                ev = {"kind": kind, "initial": initial, "final": final}
                if lik.sum() == 0:  # likeme's fallback rule: the network gives it probability 0
                    p_ev = _q(ve, "final", {"kind": kind, "initial": initial}, d.states)[f]
                    assert p_ev == 0
                    continue
                got = _q(ve, "goal", ev, d.goal_names)
                want = gm.goal_posterior(kind, initial, final)
                np.testing.assert_allclose(got, list(want.values()), atol=1e-12)
                n += 1
    return n


@pytest.mark.parametrize("fmt", ["bif", "xmlbif"])
def test_paper_model_posteriors_equal_pgmpy(fmt):
    model = learn("gambit")
    bn = _read(network_text(model, fmt=fmt), fmt)
    assert set(bn.nodes()) == {"kind", "initial", "goal", "action", "final"}
    assert sorted(bn.get_parents("final")) == ["action", "initial", "kind"]
    assert sorted(bn.get_parents("action")) == ["goal", "initial", "kind"]
    assert _agree(model, bn) >= 90  # every explored row, reachable goal, explained demo


def models():
    """Random domains (1-2 kinds, 2-3 states, 1-3 actions, default or random goals) with
    counts 0..3: unexplored pairs and unreachable goals happen often."""
    return random_models(max_states=3, max_actions=3, max_count=3, priors=(0.0, 0.0, 0.5))


@pytest.mark.slow
@settings(max_examples=8, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(models(), st.sampled_from(["bif", "xmlbif"]))
def test_random_models_posteriors_equal_pgmpy(model, fmt):
    text = network_text(model, fmt=fmt)
    bn = _read(text, fmt)
    has_zero_row = not model.transitions.explored_.all() and model.prior == 0
    assert (UNEXPLORED in text) == (has_zero_row or not model.goals.reachable_.all())
    assert (NO_ACTION in text) == (not model.goals.reachable_.all())
    _agree(model, bn)


def test_pyagrum_reads_both_formats(tmp_path):
    gum = pytest.importorskip("pyagrum")  # the bench extra; `make test` installs it
    model = learn("gambit")
    d = model.domain
    for name in ("net.bif", "net.bifxml"):
        path = export_network(model, tmp_path / name)
        bn = gum.loadBN(str(path))
        assert set(bn.names()) == {"kind", "initial", "goal", "action", "final"}
        ie = gum.LazyPropagation(bn)
        for kind in d.kinds:
            for initial in d.start_states:
                for final in d.states:
                    if model.goals.goal_likelihood(d.kinds.index(kind), d.states.index(initial),
                                                   d.states.index(final)).sum() == 0:
                        continue
                    ie.setEvidence({"kind": kind, "initial": initial, "final": final})
                    ie.makeInference()
                    post = ie.posterior("goal")
                    got = [post[{"goal": g}] for g in d.goal_names]
                    want = model.goals.goal_posterior(kind, initial, final)
                    np.testing.assert_allclose(got, list(want.values()), atol=1e-12)


def test_names_bif_cannot_hold_are_refused_with_the_fix():
    dom = Domain(states=("on table", "gone"), actions=("push",), kinds=("box",))
    model = Model.from_counts(np.ones(dom.shape, dtype=np.int64), dom)
    with pytest.raises(DataError, match=r"'on table' is not a BIF word.*--format xmlbif"):
        network_text(model, fmt="bif")
    bn = _read(network_text(model, fmt="xmlbif"), "xmlbif")
    assert "on table" in bn.get_cpds("initial").state_names["initial"]


def likeme(*args):
    return subprocess.run([sys.executable, "-m", "likeme.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=120)


def test_export_command(tmp_path):
    model = tmp_path / "model.json"
    assert likeme("learn", "gambit", "-o", model).returncode == 0
    out = tmp_path / "paper.bif"
    proc = likeme("export", model, "-o", out)
    assert proc.returncode == 0, proc.stderr
    assert f"wrote {out} (bif)" in proc.stdout
    assert out.read_text() == network_text(learn("gambit"), fmt="bif")  # parsed above
    proc = likeme("export", model, "--format", "xmlbif", "-o", tmp_path / "paper.txt")
    assert proc.returncode == 0 and "<BIF VERSION=\"0.3\">" in (tmp_path / "paper.txt").read_text()


@pytest.mark.parametrize("args, message", [
    (["MODEL", "-o", "net.csv"], "cannot tell the format from '.csv'; give --format"),
    (["missing.json", "-o", "net.bif"], "missing.json: no such model file"),
    (["MODEL", "-o", "no/such/dir/net.bif"], "cannot write network"),
])
def test_export_bad_input_is_one_line(tmp_path, args, message):
    model = tmp_path / "model.json"
    assert likeme("learn", "gambit", "-o", model).returncode == 0
    args = [str(model) if a == "MODEL" else str(tmp_path / a) if "." in a else a for a in args]
    proc = likeme("export", *args)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and message in proc.stderr, proc.stderr
    assert not list(tmp_path.glob("net*")) and not list(tmp_path.glob(".net*"))


def test_the_export_command_offers_every_registered_format_and_each_suffix_implies_it(tmp_path):
    """NETWORK_FORMATS is the one list: `likeme export --format`'s choices, and every suffix
    a format declares writes that format's text."""
    import argparse

    from likeme.commands import export
    from likeme.io.formats import NETWORK_FORMATS, format_for

    parser = argparse.ArgumentParser()
    export.add_arguments(parser)
    action = next(a for a in parser._actions if a.dest == "format")
    assert tuple(action.choices) == tuple(NETWORK_FORMATS)
    model = learn("gambit")
    for name, fmt in NETWORK_FORMATS.items():
        for suffix in fmt.suffixes:
            assert format_for(f"net{suffix.upper()}") == name
            path = export_network(model, tmp_path / f"net{suffix}")
            assert path.read_text() == network_text(model, fmt=name)
