"""Learning (Algorithm 1): from the robot's own trials to a model.

The exploration log or counts table (``experience``), the Dirichlet transition model
``P(X_f | X_i, A)`` per object kind with its empirical-Bayes and aimed priors, the goal
model of Fig. 2, the shipped datasets, and ``Model``, the saved bundle of all of it. It
may import numpy, scipy.special, ``likeme.base`` and the other rooms of ``likeme.core``
(the goal model reuses the decision rule of ``likeme.core.decisions``). The package
itself imports nothing, so its modules load one by one and its name never shadows a
function ``likeme.core`` exports.
"""
