"""Model: a domain, its learned transition model and goal model; learned from data, saved
and loaded as a validated JSON file (``"format": "likeme-model"``, ``"version"``: 1, or 2
for a model with the shared prior, plain or tilted, which a reader of version 1 would not
know; both load)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from likeme.base.errors import (
    DataError,
    DomainError,
    LikemeError,
    ModelFileError,
    UnknownNameError,
)
from likeme.base.files import load_json, read_bounded, write_atomic
from likeme.core.domain import Domain
from likeme.core.learning.datasets import DATASETS, dataset_text
from likeme.core.learning.experience import (
    MAX_COUNT,
    check_count,
    count_log,
    read_counts,
    read_log_header,
)
from likeme.core.learning.goals import GoalModel
from likeme.core.learning.shared_prior import SHARED, check_similarity
from likeme.core.learning.tilted_prior import SHARED_TILT
from likeme.core.learning.transitions import TransitionModel, check_model_prior

__all__ = ["Model", "learn", "load_model", "FORMAT", "VERSION", "SHARED_VERSION",
           "MAX_MODEL_BYTES"]

FORMAT = "likeme-model"
VERSION = 1
#: The version a model with the shared prior is written as (likeme.core.learning.shared_prior).
SHARED_VERSION = 2
#: The priors with kind weights (``similarity``): the shared prior and the tilted one.
_WEIGHTED = (SHARED, SHARED_TILT)
_READS = (VERSION, SHARED_VERSION)

#: Largest model file read [bytes], checked before reading: 64 MiB holds the counts of a
#: domain with ~4 million (kind, state, action, next state) cells.
MAX_MODEL_BYTES = 64 << 20


class Model:
    """What the robot knows: ``domain``, ``transitions`` (fitted TransitionModel), ``goals``
    (GoalModel) and the Dirichlet ``prior`` they were learned with."""

    def __init__(self, transitions: TransitionModel) -> None:
        self.transitions = transitions
        self.goals = GoalModel(transitions)
        self.domain: Domain = transitions.domain_
        self.prior: float | str = (transitions.prior if isinstance(transitions.prior, str)
                                   else float(transitions.prior))
        #: ``(K, K)`` weights of the shared prior (how alike the kinds are), None: alike.
        self.similarity: np.ndarray | None = transitions.similarity

    @classmethod
    def from_counts(cls, counts: np.ndarray, domain: Domain | None = None,
                    prior: float | str = 0.0, *, similarity: np.ndarray | None = None
                    ) -> Model:
        """A model from a counts array ``(n_kinds, n_states, n_actions, n_states)``;
        ``similarity`` ``(n_kinds, n_kinds)``: the shared prior's weights (only with
        prior "shared" or "shared-tilt"; None: every kind alike)."""
        domain = domain or Domain.default()
        if similarity is not None:
            if prior not in _WEIGHTED:
                raise DataError(f"kind similarity weights need prior {SHARED!r} or "
                                f"{SHARED_TILT!r}, got {prior!r}")
            similarity = check_similarity(similarity, len(domain.kinds))
        return cls(TransitionModel(domain=domain, prior=prior,
                                   similarity=similarity).fit_counts(counts))

    @property
    def counts(self) -> np.ndarray:
        """``(n_kinds, n_states, n_actions, n_states)`` int64 trial counts."""
        return self.transitions.counts_

    def to_dict(self) -> dict[str, Any]:
        version = SHARED_VERSION if self.prior in _WEIGHTED else VERSION
        out = {"format": FORMAT, "version": version, "domain": self.domain.to_dict(),
               "prior": self.prior, "counts": self.counts.tolist()}
        if self.similarity is not None:
            out["similarity"] = self.similarity.tolist()
        return out

    def save(self, path: str | Path) -> None:
        """Write atomically (temp file in the same folder + rename): a failure leaves any
        old file as it was. Raises ModelFileError."""
        path = Path(path)
        text = json.dumps(self.to_dict(), separators=(",", ":")) + "\n"
        write_atomic(path, text, error=ModelFileError, what="model")

    def __repr__(self) -> str:
        d = self.domain
        return (f"Model(kinds={list(d.kinds)}, states={len(d.states)}, actions={len(d.actions)}, "
                f"trials={int(self.counts.sum())}, prior={self.prior})")


def _valid_counts(raw: Any, domain: Domain, where: str) -> np.ndarray:
    shape = _shape(raw)
    if shape != domain.shape:
        raise ModelFileError(f"{where}: counts have shape {shape}, the domain needs "
                             f"(n_kinds, n_states, n_actions, n_states) = {domain.shape}")
    flat = [x for a in raw for b in a for c in b for x in c]
    total = 0
    try:
        for x in flat:
            total += check_count(x, f"{where}: counts")
    except DataError as exc:
        raise ModelFileError(str(exc)) from None
    if total > MAX_COUNT:
        raise ModelFileError(f"{where}: counts add up to {total}, more than the maximum "
                             f"{MAX_COUNT} (2**53)")
    return np.array(flat, dtype=np.int64).reshape(domain.shape)


def _shape(raw: Any) -> tuple[int, ...] | None:
    """The shape of a nested list of 4 levels, or None if it is not one (ragged too)."""
    shape: list[int] = []
    level = [raw]
    for _ in range(4):
        if not all(isinstance(x, list) for x in level):
            return None
        sizes = {len(x) for x in level}
        if len(sizes) != 1:
            return None
        shape.append(sizes.pop())
        level = [y for x in level for y in x]
    return tuple(shape)


def load_model(path: str | Path) -> Model:
    """Read and validate a model file (never pickle; at most MAX_MODEL_BYTES, checked
    before reading). Raises ModelFileError."""
    path = Path(path)
    text = read_bounded(path, limit=MAX_MODEL_BYTES, error=ModelFileError, what="model file")
    data = load_json(text, where=str(path),
                     error=ModelFileError)
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise ModelFileError(f"{path}: not a likeme model file (no \"format\": \"{FORMAT}\")")
    if data.get("version") not in _READS:
        raise ModelFileError(f"{path}: unsupported model version {data.get('version')!r}; "
                             f"this likeme reads versions {VERSION} and {SHARED_VERSION}")
    for key in ("domain", "counts"):
        if key not in data:
            raise ModelFileError(f"{path}: model file has no {key!r}")
    try:
        domain = Domain.from_dict(data["domain"], where=f"{path}: domain")
        prior = check_model_prior(data.get("prior", 0.0))
        similarity = _similarity(data.get("similarity"), domain, prior)
    except LikemeError as exc:
        msg = str(exc)
        raise ModelFileError(msg if msg.startswith(str(path)) else f"{path}: {msg}") from None
    counts = _valid_counts(data["counts"], domain, str(path))
    return Model.from_counts(counts, domain, prior, similarity=similarity)


def _similarity(raw: Any, domain: Domain, prior: float | str) -> np.ndarray | None:
    """A model file's ``"similarity"`` (absent: None), or DataError."""
    if raw is None:
        return None
    if prior not in _WEIGHTED:
        raise DataError(f"similarity: only a model with prior {SHARED!r} or {SHARED_TILT!r} "
                        f"has one, this one has prior {prior!r}")
    if not (isinstance(raw, list) and all(
            isinstance(row, list) and all(isinstance(x, (int, float)) and not isinstance(x, bool)
                                          for x in row) for row in raw)):
        raise DataError("similarity: must be a table (a list of lists) of numbers, one row "
                        "and column per kind")
    if len({len(row) for row in raw}) > 1:
        raise DataError("similarity: rows of different lengths; one row and column per kind")
    return check_similarity(raw, len(domain.kinds))


def _domain(domain: Domain | str | Path | None) -> Domain:
    if domain is None:
        return Domain.default()
    if isinstance(domain, Domain):
        return domain
    return Domain.from_toml(domain)


def learn(source: str | Path, domain: Domain | str | Path | None = None,
          prior: float | str = 0.0, *, similarity: np.ndarray | None = None) -> Model:
    """Learn a model from a JSON Lines log (``.jsonl``), a counts table (``.csv``) or a
    built-in dataset name (``"gambit"``; a str naming a dataset is that dataset even where
    a file or folder of that name exists: a path to one is a ``Path`` or ``"./gambit"``).
    ``domain``: a Domain, a TOML path or None (the
    log's own domain when its header records one, else the paper's). ``prior``:
    Dirichlet pseudo-count (0 = maximum likelihood), "aimed", "shared" or "shared-tilt"
    (likeme.core.learning.transitions.check_model_prior); ``similarity``: the shared
    prior's ``(K, K)`` weights (Model.from_counts). Logs are read as a stream."""
    model = _learn(source, domain, prior)
    if similarity is None:
        return model
    return Model.from_counts(model.counts, model.domain, model.prior, similarity=similarity)


def _learn(source: str | Path, domain: Domain | str | Path | None, prior: float | str) -> Model:
    path = Path(source)
    if domain is None and path.suffix.lower() == ".jsonl" and path.is_file():
        return _learn_log(path, prior)
    dom = _domain(domain)
    if path.suffix.lower() == ".jsonl" and path.is_file():
        _same_names(path, dom)
    prior = check_model_prior(prior)
    if isinstance(source, str) and source in DATASETS:
        counts = read_counts(str(source), dom, text=dataset_text(str(source)))
        return Model.from_counts(counts, dom, prior)
    suffix = path.suffix.lower()
    if suffix not in (".jsonl", ".csv"):
        raise DataError(f"{path}: unknown input type {path.suffix or '(none)'!r}; valid: a .jsonl "
                        f"log, a .csv counts table, or a dataset: {', '.join(DATASETS)}")
    if suffix == ".jsonl":
        return Model.from_counts(count_log(path, dom), dom, prior)
    return Model.from_counts(read_counts(path, dom), dom, prior)


def _same_names(path: Path, domain: Domain) -> None:
    """DomainError naming the first kind, state or action in which ``domain`` differs from
    the one the log's header records (a log without one is not checked here)."""
    header = read_log_header(path)
    if header is None:
        return
    logged = Domain.from_dict(header["domain"], where=f"{path}:1: domain")
    diff = logged.first_difference(domain, ("kind", "state", "action"))
    if diff is not None:
        axis, j, x, y = diff
        raise DomainError(f"{path}: {axis} {j} is {x} in the log but {y} in "
                          "the given domain; re-learning with another domain needs "
                          "the log's kinds, states and actions, in its order")


def _learn_log(path: Path, prior: float | str) -> Model:
    """A log in the domain its header records (else the paper's); a name that domain
    lacks says which domain was used."""
    header = read_log_header(path)
    if header is None:
        dom, used = Domain.default(), "the paper's default domain (the log records none)"
    else:
        dom = Domain.from_dict(header["domain"], where=f"{path}:1: domain")
        used = f"the domain the log records ({header.get('source', 'unnamed')})"
    try:
        counts = count_log(path, dom)
    except UnknownNameError as exc:
        exc.args = (f"{exc} (in {used}; give the domain it was explored in with "
                    "--domain FILE)",)
        raise exc from None
    return Model.from_counts(counts, dom, check_model_prior(prior))
