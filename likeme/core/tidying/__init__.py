"""Tidying a table: the scene (every object, where it started and where the person left
it), arrangement rules, the rule behind a demonstration inferred "like me", and the rule
applied to every object, each move planned.

It may import numpy, scipy.special, ``likeme.base`` and the other rooms of
``likeme.core``. The package itself imports nothing, so its modules load one by one and
its name never shadows a function ``likeme.core`` exports.
"""
