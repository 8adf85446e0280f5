"""Shared procedural scene parts for the perception tests: three objects (a green pear, a
yellow lemon and a skin-coloured brown chicken) as ray-cast ellipsoids."""

from likeme.perception.synthetic import Ellipsoid

PEAR = Ellipsoid((0.05, 0.28, 0.03), (0.05, 0.03, 0.03), (120, 180, 60), yaw=0.5)
LEMON = Ellipsoid((-0.2, -0.25, 0.04), (0.04, 0.04, 0.04), (230, 210, 40))
CHICKEN = Ellipsoid((0.3, -0.1, 0.035), (0.06, 0.035, 0.035), (160, 100, 50), yaw=-1.0)
OBJECTS = (PEAR, LEMON, CHICKEN)
