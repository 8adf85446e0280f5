"""Stable per-trial seeds (the one definition is likeme.base.seeds, which ``learn`` also
uses to check that a log is one experiment)."""

from __future__ import annotations

from likeme.base.seeds import trial_seed

__all__ = ["trial_seed"]
