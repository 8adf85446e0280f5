"""The domain file: states and their regions, actions, object kinds, motions -- said once.

``load_domain(None)`` is the paper's domain, shipped as ``likeme/data/domains/paper.toml``;
``load_domain(path)`` reads any domain file (TOML). Everything else -- perception's
state of a detection, the simulator's ground truth, its skills and objects -- is built
from the DomainSpec, so no code depends on a state, action or kind's name.
This layer sits between core and perception: numpy, the standard library and
``likeme.core`` only.
"""

from likeme.spec.actions import ActionSpec, MotionSpec
from likeme.spec.builtin import BUILTIN_KINDS
from likeme.spec.domain_spec import DomainSpec
from likeme.spec.kinds import KindSpec, Primitive
from likeme.spec.load import PAPER, load_domain, parse_domain
from likeme.spec.regions import Region, Spawn
from likeme.spec.shapes import Band, Disc, HalfPlane, Polygon, Rectangle
from likeme.spec.table import Table

__all__ = [
    "ActionSpec", "BUILTIN_KINDS", "Band", "Disc", "DomainSpec", "HalfPlane", "KindSpec",
    "MotionSpec", "PAPER", "Polygon", "Primitive", "Rectangle", "Region", "Spawn", "Table",
    "load_domain", "parse_domain",
]
