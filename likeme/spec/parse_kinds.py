"""[kinds.*] of a domain file -> KindSpec (see ``likeme.spec.kinds`` for the meaning).

Keys of ``[kinds.NAME]``: ``builtin`` (pear, lemon, chicken: start from that definition;
other keys override it), or exactly one of ``geoms`` (a list of primitives: ``type``,
``size``, ``pos``, optional ``friction``), ``mjcf`` (an MJCF fragment of ``<geom>``
elements) or ``mesh`` (with ``mesh_scale``), and ``mass``, ``rgba``, ``friction``,
``condim``, ``friction_scale``, ``mass_scale``. File paths are relative to the domain
file; a missing file, or one larger than ``MAX_ASSET_BYTES``, is refused here.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

from likeme.spec import values as v
from likeme.spec.builtin import BUILTIN_KINDS
from likeme.spec.kinds import PRIMITIVES, KindSpec, Primitive

__all__ = ["parse_kind", "MAX_ASSET_BYTES", "MAX_GEOMS", "GEOM_SIZE_RANGE", "MASS_RANGE"]

MAX_ASSET_BYTES = 50 * 1024 * 1024  # [bytes] largest MJCF or mesh file a kind may name
MAX_GEOMS = 64                       # most primitives in one kind
#: Range of a primitive's sizes (half-extents, radii) [m]: below 0.1 mm MuJoCo's inertia
#: and collision computations break down; above 2 m it is no object for a tabletop.
GEOM_SIZE_RANGE = (1e-4, 2.0)
#: Range of a kind's mass [kg]: a gram to a hundred kilograms keeps the simulation stable.
MASS_RANGE = (1e-3, 100.0)
_KEYS = ("builtin", "geoms", "mjcf", "mesh", "mesh_scale", "mass", "rgba", "friction",
         "condim", "friction_scale", "mass_scale")
_GEOM_KEYS = ("type", "size", "pos", "friction")


def parse_kind(where: v.Where, kind: str, raw: Any, folder: Path | None) -> KindSpec:
    key = f"kinds.{kind}"
    d = v.table(where, key, raw)
    v.keys(where, key, d, _KEYS)
    sources = [k for k in ("builtin", "geoms", "mjcf", "mesh") if k in d]
    if len(sources) != 1:
        raise where.error(key, "give exactly one of builtin, geoms, mjcf or mesh"
                               + (f" (got {', '.join(sources)})" if sources else ""))
    fields: dict[str, Any] = {}
    if "builtin" in d:
        base = BUILTIN_KINDS[v.name(where, f"{key}.builtin", d["builtin"], BUILTIN_KINDS,
                                    "built-in kind")]
    else:
        if "mass" not in d:
            raise where.error(key, "missing key 'mass' ([kg])")
        base = KindSpec(geoms=(), mass=1.0, rgba=(0.5, 0.5, 0.5, 1.0))
    if "geoms" in d:
        fields["geoms"] = _geoms(where, f"{key}.geoms", d["geoms"])
    for file_key in ("mjcf", "mesh"):
        if file_key in d:
            fields[file_key] = _asset(where, f"{key}.{file_key}", d[file_key], folder)
    if "mesh_scale" in d:
        fields["mesh_scale"] = v.vector(where, f"{key}.mesh_scale", d["mesh_scale"], 3,
                                        positive=True)
    if "mass" in d:
        fields["mass"] = v.number(where, f"{key}.mass", d["mass"], positive=True)
        if not MASS_RANGE[0] <= fields["mass"] <= MASS_RANGE[1]:
            raise where.error(f"{key}.mass", f"must be in {MASS_RANGE[0]:g}..{MASS_RANGE[1]:g} "
                                             f"kg, got {d['mass']!r}")
    if "rgba" in d:
        rgba = v.vector(where, f"{key}.rgba", d["rgba"], (3, 4))
        if not all(0.0 <= c <= 1.0 for c in rgba):
            raise where.error(f"{key}.rgba", f"components must be in [0, 1], got {d['rgba']!r}")
        fields["rgba"] = (*rgba, 1.0) if len(rgba) == 3 else rgba
    if "friction" in d:
        fields["friction"] = v.triple(where, f"{key}.friction", d["friction"], positive=True)
    if "condim" in d:
        if isinstance(d["condim"], bool):
            raise where.error(f"{key}.condim", f"unknown condim {d['condim']!r}; valid: 1, 3, "
                                               "4, 6")
        fields["condim"] = int(v.name(where, f"{key}.condim", d["condim"], (1, 3, 4, 6),
                                      "condim"))
    for scale in ("friction_scale", "mass_scale"):
        if scale in d:
            lo, hi = v.vector(where, f"{key}.{scale}", d[scale], 2, positive=True)
            if lo > hi:
                raise where.error(f"{key}.{scale}", f"must be [low, high], got {d[scale]!r}")
            fields[scale] = (lo, hi)
    return dataclasses.replace(base, **fields)


def _geoms(where: v.Where, key: str, raw: Any) -> tuple[Primitive, ...]:
    if not isinstance(raw, list) or not raw or len(raw) > MAX_GEOMS:
        raise where.error(key, f"must be a list of 1 to {MAX_GEOMS} primitives, got {raw!r}")
    out = []
    for i, g in enumerate(raw):
        k = f"{key}[{i}]"
        g = v.table(where, k, g)
        v.keys(where, k, g, _GEOM_KEYS, ("type", "size"))
        t = v.name(where, f"{k}.type", g["type"], PRIMITIVES, "primitive")
        size = v.vector(where, f"{k}.size", g["size"], PRIMITIVES[t], positive=True)
        if not all(GEOM_SIZE_RANGE[0] <= x <= GEOM_SIZE_RANGE[1] for x in size):
            raise where.error(f"{k}.size", f"every size must be in {GEOM_SIZE_RANGE[0]:g}.."
                                           f"{GEOM_SIZE_RANGE[1]:g} m, got {g['size']!r}")
        pos = v.triple(where, f"{k}.pos", g.get("pos", [0.0, 0.0, 0.0]))
        friction = (v.triple(where, f"{k}.friction", g["friction"], positive=True)
                    if "friction" in g else None)
        out.append(Primitive(t, size, pos, friction))
    return tuple(out)


def _asset(where: v.Where, key: str, raw: Any, folder: Path | None) -> str:
    path = Path(v.text(where, key, raw))
    if not path.is_absolute() and folder is not None:
        path = folder / path
    try:
        size = path.stat().st_size
    except OSError as exc:
        raise where.error(key, f"cannot read {path} ({exc.strerror or exc})") from None
    if not path.is_file():
        raise where.error(key, f"{path} is not a file")
    if size > MAX_ASSET_BYTES:
        raise where.error(key, f"{path} is {size} bytes; the limit is {MAX_ASSET_BYTES}")
    return str(path)
