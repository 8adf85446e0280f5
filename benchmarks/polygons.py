"""Loading a domain file whose table and first region are polygons of N points: the
whole load (parse, simple-polygon check, region check on the grid, centres, spawns).

A star-shaped table (radii 0.8 and 0.7 m alternating, N points) and a half-disc region
of N points (radius 2 m, clipped to the table), beside a half-plane and outside.

    .venv/bin/python benchmarks/polygons.py [--points 16 64 256 1024]
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time
from pathlib import Path

from likeme.base.limits import MAX_POLYGON_POINTS
from likeme.spec import load_domain


def domain_text(n: int) -> str:
    """A valid domain file with an ``n``-point polygon table and region."""
    star = ", ".join(f"[{r * math.cos(a):.6f}, {r * math.sin(a):.6f}]"
                     for i in range(n)
                     for a, r in [(2 * math.pi * i / n, 0.8 if i % 2 == 0 else 0.7)])
    half = ", ".join(f"[{2 * math.cos(math.pi * i / (n - 3)):.6f}, "
                     f"{2 * math.sin(math.pi * i / (n - 3)):.6f}]" for i in range(n - 2))
    return ('states = ["a", "b", "out"]\nactions = ["push_a", "push_b", "push_out"]\n'
            'kinds = ["pear"]\n'
            f'[table]\nshape = "polygon"\npoints = [{star}]\n'
            f'[regions.a]\nshape = "polygon"\npoints = [{half}]\ncentre = [0.0, 0.3]\n'
            '[regions.b]\nshape = "half_plane"\nnormal = [0, -1]\n'
            '[regions.out]\nshape = "outside"\ncentre = [0, 0.9]\n')


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, nargs="+",
                        default=[16, 64, 256, MAX_POLYGON_POINTS])
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.points:
            path = Path(tmp) / f"d{n}.toml"
            path.write_text(domain_text(n))
            start = time.perf_counter()
            load_domain(path)
            print(f"{n:5d} points: load_domain {time.perf_counter() - start:6.2f} s")


if __name__ == "__main__":
    main()
