"""The loops: everything that drives a robot. The trial primitives they share (lay out one
object, look, ``likeme.loops.trial``), self-discovery (``likeme.loops.explore``:
Algorithm 1 on a local pool of robots or on Ray, uniform or directed), watching a
demonstration (``seen``), imitating it (``imitate``, the closed loop ``pursue``),
tidying a table (``tidy_loop``, looking at it again through ``table_view``).

The loops may import ``likeme.base``, ``likeme.core``, ``likeme.spec``,
``likeme.perception``, ``likeme.robot`` and ``likeme.world`` (the simulated robot is the
default), never the experiments, the formats of other tools or the command line. The
package itself imports nothing, so importing one loop loads only what it needs.
"""
