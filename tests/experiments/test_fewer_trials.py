"""The fewer-trials studies on a small synthetic bank: what each strategy sees, and what
must come out whatever the numbers (the same trials give the same decisions)."""

from __future__ import annotations

import numpy as np
import pytest

from likeme.core import Domain
from likeme.core.uncertainty.teacher import allowed_cells
from likeme.experiments.exploration import bank_from_records, replay_order
from likeme.experiments.teacher_study import FAVOURITE_SHARE, FAVOURITES, teacher, teacher_study
from likeme.experiments.transfer import transfer_counts, transfer_study


def _bank(*, alike: bool, per_row: int = 12, seed: int = 0):
    """Kinds that behave the same (alike) or each its own way."""
    d = Domain.default()
    rng = np.random.default_rng(seed)
    shared = rng.dirichlet([0.3] * 3, size=(len(d.states), len(d.actions)))
    records = []
    for kind in d.kinds:
        own = shared if alike else rng.dirichlet([0.3] * 3, size=shared.shape[:2])
        for s in d.start_states:
            for a, action in enumerate(d.actions):
                p = own[d.index("state", s), a]
                for t in range(per_row):
                    records.append({"kind": kind, "state": s, "action": action, "trial": t,
                                    "next_state": d.states[rng.choice(3, p=p)]})
    return bank_from_records(records, d)


def test_transfer_counts_give_the_new_kind_its_trials_only():
    bank = _bank(alike=True)
    order = replay_order(bank, 0)
    c = transfer_counts(bank, order, new=1, n=2, others=5)
    n = c.sum(axis=-1)[:, [0, 1]]
    assert (n[1] == 2).all() and (n[0] == 5).all() and (n[2] == 5).all()
    assert (transfer_counts(bank, order, new=1, n=0, others=None).sum(axis=-1)[0, :2] == 12).all()


@pytest.mark.slow
def test_kinds_alike_transfer_and_kinds_apart_do_not_mislead():
    alike = transfer_study(_bank(alike=True), per_row=(1, 10), seeds=range(2), others=10)
    assert alike.mean("shared")[0] > alike.mean("alone")[0] + 0.15
    assert np.nanmin(alike.strength) > 5  # the kinds agree: a strong prior
    apart = transfer_study(_bank(alike=False), per_row=(1, 10), seeds=range(2), others=10)
    assert np.nanmean(apart.strength) < np.nanmean(alike.strength)


def test_a_teacher_favours_a_few_cells():
    allowed = allowed_cells(Domain.default())
    p = teacher(allowed, np.random.default_rng(1))
    assert p.sum() == pytest.approx(1.0) and (p[~allowed] == 0).all()
    top = np.sort(p[allowed])[::-1]
    assert top[:FAVOURITES].sum() == pytest.approx(FAVOURITE_SHARE)


@pytest.mark.slow
def test_with_one_trial_per_row_every_strategy_has_the_same_trials():
    r = teacher_study(_bank(alike=False), per_row=(1, 2), seeds=range(2), per_demo=6)
    first = {name: acc[:, 0] for name, acc in r.accuracy.items()}
    assert np.array_equal(first["teacher-directed"], first["uniform"])
    assert np.array_equal(first["directed"], first["uniform"])
    assert r.accuracy["uniform"].shape == (2, 2)


@pytest.mark.slow
def test_the_report_section_writes_its_figure_and_tables(tmp_path):
    from matplotlib.image import imread

    from likeme.experiments.fewer_trials import fewer_trials_study

    bank = _bank(alike=True, per_row=2)
    records = [{"kind": bank.domain.kinds[k], "state": bank.domain.states[s],
                "action": bank.domain.actions[a], "trial": t,
                "next_state": bank.domain.states[x]}
               for (k, s, a), out in bank.outcomes.items() for t, x in enumerate(out)]
    figure, md, section = fewer_trials_study(tmp_path, records, bank.domain, seeds=2, tau=0.5)
    assert imread(figure).shape[1] > 1000
    text = md.read_text()
    assert "## A new kind" in text and "| 2 |" in text and "teacher-directed" in text
    assert "<img src=fewer-trials.png>" in section


@pytest.mark.slow
def test_weights_of_one_are_the_plain_shared_prior_and_no_likeness_is_alone():
    from likeme.experiments.transfer import ALIKE, ALIKE_DIRECTED, DIRECTED

    bank = _bank(alike=False, per_row=6)
    r = transfer_study(bank, per_row=(0, 2), seeds=range(2), others=6,
                       similarity=np.ones((3, 3)))
    assert np.array_equal(r.accuracy[ALIKE], r.accuracy["shared"])
    assert np.array_equal(r.accuracy[ALIKE_DIRECTED], r.accuracy[DIRECTED])
    apart = transfer_study(bank, per_row=(0, 2), seeds=range(2), others=6,
                           similarity=np.eye(3))  # no kind like another: nothing shared
    assert np.array_equal(apart.accuracy[ALIKE], apart.accuracy["alone"])


@pytest.mark.slow
def test_the_tilted_prior_before_the_new_kinds_first_trial_is_the_shared_one():
    from likeme.experiments.transfer import DIRECTED, TILT, TILT_DIRECTED

    r = transfer_study(_bank(alike=False, per_row=6), per_row=(0, 2), seeds=range(2),
                       others=6, tilt=True)
    assert np.array_equal(r.accuracy[TILT][:, :, 0], r.accuracy["shared"][:, :, 0])
    assert np.array_equal(r.accuracy[TILT_DIRECTED][:, :, 0], r.accuracy[DIRECTED][:, :, 0])
    assert "shared-tilt" not in transfer_study(_bank(alike=True, per_row=6), per_row=(0,),
                                               seeds=range(1), others=6).accuracy


def test_the_whole_table_takes_more_curves_and_budgets():
    from likeme.experiments.whole_table import DIRECTED, UNIFORM, whole_table

    bank = _bank(alike=True, per_row=6)
    label = "one a round"
    c = whole_table(bank, seeds=range(2), uniform=(1, 2), directed=(1, 2),
                    extra=((label, DIRECTED[0][1], 0.0, 1),), also=(40,))
    assert list(c.budgets[label]) == [36, 40, 72] == list(c.budgets[DIRECTED[0][0]])
    assert list(c.budgets[UNIFORM]) == [36, 72]
    assert np.array_equal(c.accuracy[label][:, 0], c.accuracy[DIRECTED[0][0]][:, 0])
