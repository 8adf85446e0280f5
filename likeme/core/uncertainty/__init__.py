"""What the model does not know: the Dirichlet and Beta posteriors of its own
probabilities, and the value of information of more trials that directed exploration
spends them on (the ``value``, ``correct`` and ``thompson`` objectives).

It may import numpy, scipy.special, ``likeme.base`` and the other rooms of
``likeme.core``. The package itself imports nothing, so its modules load one by one and
its name never shadows a function ``likeme.core`` exports.
"""
