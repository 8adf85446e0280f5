"""Stable per-trial seeds (the one definition is likeme.core.seeds, which ``learn`` also
uses to check that a log is one experiment)."""

from __future__ import annotations

from likeme.core.seeds import trial_seed

__all__ = ["trial_seed"]
