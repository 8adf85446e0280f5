"""Deciding (Algorithm 2): infer the goal of a demonstration, choose the action most likely
to reach it, and act or ask the human.

The exact-inference helpers, the one act-or-ask rule, every decision at once
(``batch``), goal inference over multi-step pursuit, and the paper's Table I
(``evaluate``). It may import numpy, scipy.special, ``likeme.base`` and the other rooms
of ``likeme.core``. The package itself imports nothing, so its modules load one by one
and its name never shadows a function ``likeme.core`` exports.
"""
