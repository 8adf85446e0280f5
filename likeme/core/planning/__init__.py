"""Planning: costs and rewards (``Costs``), the learned transitions as sparse rows, and the
finite-horizon act-or-ask planner (dynamic programming with action elimination) that
looks several steps ahead and counts asking the human as one of its actions.

It may import numpy, scipy.special, ``likeme.base`` and the other rooms of
``likeme.core``. The package itself imports nothing, so its modules load one by one and
its name never shadows a function ``likeme.core`` exports.
"""
