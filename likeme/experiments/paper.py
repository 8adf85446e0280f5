"""The paper's published numbers (its Table I), as data tied to the paper's domain.

The shipped ``likeme/data/table1.toml`` holds Table I as printed, the robot it came from,
the states of the domain it was measured in and the paper's title of each motion's rows.
:func:`paper_table` returns it for a model of that domain -- the same states, and motions
among the table's -- and None for any other: a report of another domain has no published
numbers to compare with, and says so.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

from likeme.base.errors import DataError
from likeme.base.files import load_toml
from likeme.core import Domain

__all__ = ["PaperTable", "paper_table", "PAPER_TABLE_FILE"]

#: The packaged file of the paper's Table I (inside the ``likeme`` package).
PAPER_TABLE_FILE = "data/table1.toml"


@dataclass(frozen=True, eq=False)
class PaperTable:
    """Published success rates: ``rates[kind][motion][approach]``; ``titles[motion]``: the
    paper's title of that motion's rows; ``robot``: the robot they came from; ``states``:
    the domain they were measured in; ``note``: where the method and the print differ."""

    rates: Mapping[str, Mapping[str, Mapping[str, float]]]
    titles: Mapping[str, str]
    robot: str
    states: tuple[str, ...]
    tau: float
    note: str

    def applies_to(self, domain: Domain) -> bool:
        """Whether ``domain`` is the one these numbers were measured in: the same states,
        and every motion of it one the table has rows for."""
        return domain.states == self.states and set(domain.motions) <= set(self.titles)


@lru_cache(maxsize=1)
def _shipped() -> PaperTable:
    """The packaged Table I, read once (a constant file of the installed package)."""
    text = resources.files("likeme").joinpath(PAPER_TABLE_FILE).read_text("utf-8")
    d = load_toml(text, where=PAPER_TABLE_FILE, error=DataError)
    return PaperTable(rates=d["rates"], titles=d["titles"], robot=d["robot"],
                      states=tuple(d["states"]), tau=float(d["tau"]), note=d["note"])


def paper_table(domain: Domain | None = None) -> PaperTable | None:
    """The paper's Table I when ``domain`` (None: the paper's own) is the domain it was
    measured in, else None."""
    table = _shipped()
    if domain is None or table.applies_to(domain):
        return table
    return None
