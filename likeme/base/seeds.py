"""Stable per-trial seeds: the same (seed, kind, state, action, trial) gives the same
seed on every machine, in every order and with any number of workers.

Python's ``hash()`` is salted per process, so it is not used; a BLAKE2b digest of the
fields is.
"""

from __future__ import annotations

import hashlib

__all__ = ["trial_seed"]


def trial_seed(seed: int, *parts: object) -> int:
    """A 63-bit seed derived from ``seed`` and the trial's identifying ``parts``
    (e.g. ``"explore"``, a kind, a state, an action, a trial number).

    Stable across processes, platforms and Python versions; distinct for distinct
    parts (up to a 2**-63 collision chance). Non-negative, usable by
    ``numpy.random.default_rng``.
    """
    text = "\x1f".join([str(int(seed)), *(str(p) for p in parts)])
    digest = hashlib.blake2b(text.encode("utf-8"), digest_size=8).digest()
    return int.from_bytes(digest, "big") >> 1
