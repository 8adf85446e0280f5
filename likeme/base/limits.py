"""Every size likeme accepts is bounded: the limits, in one place, and their checks.

A size over its limit is refused *before* any work starts, with one line naming the
flag or key, the value and the valid range (``docs/reference/limits.md`` lists every
limit and why). The limits are far above anything the paper or a lab needs, and low
enough that nothing they allow can exhaust the memory of a laptop or overflow a float.
"""

from __future__ import annotations

import os
import unicodedata
from collections import Counter
from collections.abc import Iterable

from likeme.base.errors import DataError, LikemeError

__all__ = ["MAX_STATES", "MAX_ACTIONS", "MAX_KINDS", "MAX_GOALS", "MAX_TABLE_CELLS",
           "MAX_NAME_CHARS", "MAX_TRIALS", "MAX_PLANNED_TRIALS", "MAX_EXECUTIONS",
           "MAX_TIDY_CASES", "MAX_WORKERS", "MAX_PRIOR", "MAX_COST", "MAX_RULES",
           "MAX_POLYGON_POINTS",
           "check_size", "check_count_flag", "check_workers", "check_name", "duplicates",
           "usable_cpus"]

#: Most states, actions, object kinds and goals of a domain [names]: the paper has 3, 4,
#: 3 and 3; a lab's tabletop a few dozen.
MAX_STATES = 256
MAX_ACTIONS = 256
MAX_KINDS = 256
MAX_GOALS = 256
#: Most cells of a transition table, kinds x states x actions x states [cells]: 2**24
#: int64 counts are 128 MiB, and the planner holds a few tables of that shape.
MAX_TABLE_CELLS = 1 << 24
#: Longest name of a state, action, kind, goal or motion [characters]: names become
#: file names, XML attributes and CSV cells; 200 keeps a file name under 255 bytes.
MAX_NAME_CHARS = 200
#: Most trials of one (kind, state, action) in one exploration [trials]: a million
#: trials of one action is weeks of robot time.
MAX_TRIALS = 1_000_000
#: Most trials an exploration plans in all [trials]: the plan is held in memory (~100
#: bytes a trial) and every trial is a line of the log (~300 bytes): ~400 MB at most.
MAX_PLANNED_TRIALS = 1_000_000
#: Most executions of each demonstration by each approach (--executions) [runs].
MAX_EXECUTIONS = 100_000
#: Most seeded scenes of the tidy-up experiment (--tidy) [scenes].
MAX_TIDY_CASES = 100_000
#: Largest Dirichlet pseudo-count (--prior) [trials]: a prior worth more than the most
#: trials an exploration may run swamps every count; bounded, sums of it stay exact.
MAX_PRIOR = float(MAX_PLANNED_TRIALS)
#: Largest reward, cost of acting, asking or failing [cost units]: a horizon of up to
#: 1000 steps of such costs sums to at most 1e15, far from float64 overflow.
MAX_COST = 1e12
#: Most workers of one run [processes or Ray actors], even with --oversubscribe: each
#: holds a simulator (~100 MB); without it, no more than the CPUs.
MAX_WORKERS = 1024
#: Most rules of a tidy-up rule set [rules]: inference holds rules x objects tables.
MAX_RULES = 10_000
#: Most points of a polygon (the table's outline or a region) [points]: a domain file's
#: check looks at every pair of edges (simple?) and at the grid points near each edge;
#: two polygons at the limit load in about 2 s (benchmarks/polygons.py).
MAX_POLYGON_POINTS = 1024
#: Characters that no name may hold: C0/C1 control characters (not well-formed XML, and
#: line breaks in CSV and logs), surrogates and the non-characters U+FFFE, U+FFFF.
_BAD_CATEGORIES = frozenset({"Cc", "Cs"})
_NONCHARACTERS = frozenset({"\ufffe", "\uffff"})


def check_size(n: int, *, limit: int, what: str, where: str,
               error: type[LikemeError] = DataError) -> None:
    """``error`` naming ``where`` when ``n`` (how many ``what``) exceeds ``limit``."""
    if n > limit:
        raise error(f"{where}: {n} {what}, more than the limit of {limit} (see the "
                        "limits reference)")


def check_count_flag(value: object, *, flag: str, limit: int, minimum: int = 1) -> int:
    """``value`` as an int in ``minimum..limit``, or a DataError naming ``flag``."""
    if isinstance(value, bool) or not isinstance(value, int) or not minimum <= value <= limit:
        raise DataError(f"{flag} must be a whole number in {minimum}..{limit}, got {value!r}")
    return value


def usable_cpus() -> int:
    """CPUs this process may run on (its affinity mask where the OS has one)."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def check_workers(workers: object, *, cpus: int, oversubscribe: bool = False,
                  flag: str = "--workers", where: str = "this machine") -> int:
    """``workers`` as an int in 1..``cpus`` (any positive number when ``oversubscribe``),
    or a DataError naming ``flag``, the CPUs of ``where`` and ``--oversubscribe``."""
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise DataError(f"{flag} must be a positive integer, got {workers!r}")
    if workers > cpus and not oversubscribe:
        raise DataError(f"{flag} {workers} is more than the {cpus} CPUs of {where}; give "
                        f"{flag} 1..{cpus}, or add --oversubscribe to run more workers "
                        "than CPUs")
    return workers


def check_name(name: str, *, what: str, where: str,
               error: type[LikemeError] = DataError) -> str:
    """``name`` if it is safe in every format likeme writes (XML, CSV, JSON, file names):
    at most MAX_NAME_CHARS characters, no control character, no surrogate or
    non-character; ``error`` naming ``where`` and ``what`` otherwise."""
    if len(name) > MAX_NAME_CHARS:
        raise error(f"{where}: a name in {what} is {len(name)} characters long, more "
                        f"than the limit of {MAX_NAME_CHARS}: {name[:40]!r}...")
    for ch in name:
        if ch in _NONCHARACTERS or unicodedata.category(ch) in _BAD_CATEGORIES:
            raise error(f"{where}: the name {name!r} in {what} holds the control "
                            f"character U+{ord(ch):04X}; names must be printable text")
    return name


def duplicates(names: Iterable[str]) -> list[str]:
    """The names that occur more than once, sorted (linear in the number of names)."""
    return sorted(n for n, c in Counter(names).items() if c > 1)
