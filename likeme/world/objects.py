"""Object kinds as MuJoCo bodies, built from the domain file's ``likeme.spec.KindSpec``.

A primitives kind becomes one ``<geom>`` per primitive with a common density (the kind's
mass over the union's volume); the body frame sits at the centre of mass. A file kind
(``mjcf``: a fragment of ``<geom>`` elements; ``mesh``: one mesh geom carrying the mass)
keeps the file's frame; its resting height is measured on a compiled probe (``probe``),
which is also where a file that does not compile becomes a one-line DomainError.

Randomisation per trial (``randomise``), uniform within the kind's ranges, after
restoring the nominal values: sliding friction of each geom x ``friction_scale``, mass
(and inertia) x ``mass_scale``. Poses come from the state's region (``tabletop``).
"""

from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import quoteattr

import mujoco
import numpy as np

from likeme.base.errors import DomainError
from likeme.spec import KindSpec, Primitive
from likeme.world import layout

__all__ = ["object_mjcf", "asset_mjcf", "randomise", "rest_height", "probe", "MAX_FRAGMENT_BYTES"]

MAX_FRAGMENT_BYTES = 1024 * 1024  # [bytes] largest MJCF fragment read for a kind


def _num(values) -> str:
    return " ".join(f"{float(v):g}" if float(v) != 0 else "0" for v in values)


def rest_height(kind: KindSpec) -> float:
    """Height of the body frame above its resting surface [m] (upright)."""
    return kind.rest_height


def _primitive(g: Primitive, kind: KindSpec, com: float) -> str:
    friction = g.friction if g.friction is not None else kind.friction
    x, y, z = g.pos
    return (f'type="{g.type}" size="{_num(g.size)}" pos="{_num((x, y))} {z - com:.6f}" '
            f'friction="{_num(friction)}"')


def object_mjcf(name: str, kind: KindSpec, *, kind_name: str = "") -> str:
    """A free-joint ``<body>`` named ``name`` of the given kind, parked below the floor."""
    rgba = _num(kind.rgba)
    common = (f'rgba="{rgba}" group="{layout.GROUP_OBJECTS}" condim="{kind.condim}" '
              'solref="0.01 1"')
    if kind.geoms:
        density = kind.mass / sum(g.volume for g in kind.geoms)
        com = kind.rest_height
        geoms = "\n".join(f'<geom name="{name}_g{i}" {_primitive(g, kind, com)} '
                          f'density="{density:.3f}" {common}/>'
                          for i, g in enumerate(kind.geoms))
    elif kind.mesh is not None:
        geoms = (f'<geom name="{name}_g0" type="mesh" mesh="{_mesh_name(kind_name)}" '
                 f'mass="{kind.mass:g}" friction="{_num(kind.friction)}" {common}/>')
    else:
        geoms = _fragment(kind)
    return f'<body name="{name}" pos="0 0 -5"><freejoint name="{name}"/>\n{geoms}\n</body>'


def asset_mjcf(kinds: dict[str, KindSpec]) -> str:
    """The ``<asset>`` entries the kinds need (their meshes)."""
    return "\n".join(f'<mesh name="{_mesh_name(k)}" file={quoteattr(s.mesh)} '
                     f'scale="{_num(s.mesh_scale)}"/>'
                     for k, s in kinds.items() if s.mesh is not None)


def _mesh_name(kind_name: str) -> str:
    return f"kind_mesh_{kind_name}"


def _fragment(kind: KindSpec) -> str:
    assert kind.mjcf is not None   # a kind of neither geoms nor a mesh is a fragment's
    path = Path(kind.mjcf)
    try:
        if path.stat().st_size > MAX_FRAGMENT_BYTES:
            raise DomainError(f"{path}: MJCF fragment larger than {MAX_FRAGMENT_BYTES} bytes")
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise DomainError(f"{path}: cannot read MJCF fragment ({exc})") from None


def probe(kind_name: str, kind: KindSpec, *, where: str) -> float:
    """Compile the kind alone; its resting height [m] (the body frame above its lowest
    point). Raises DomainError naming ``where`` and the kind's key when MuJoCo refuses."""
    xml = (f'<mujoco><asset>{asset_mjcf({kind_name: kind})}</asset><worldbody>'
           f'{object_mjcf("probe", kind, kind_name=kind_name)}</worldbody></mujoco>')
    try:
        model = mujoco.MjModel.from_xml_string(xml)
    except (ValueError, DomainError) as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else "compile error"
        key = "mesh" if kind.mesh else "mjcf" if kind.mjcf else "geoms"
        raise DomainError(f"{where}: kinds.{kind_name}.{key}: MuJoCo cannot build the "
                          f"kind ({first})") from None
    if kind.geoms:
        return kind.rest_height
    data = mujoco.MjData(model)
    body = model.body("probe").id
    data.qpos[:3] = 0.0
    mujoco.mj_forward(model, data)
    geoms = np.flatnonzero(model.geom_bodyid == body).tolist()
    lowest = min(_lowest(model, data, g) for g in geoms)
    return float(-lowest)


def _lowest(model: mujoco.MjModel, data: mujoco.MjData, g: int) -> float:
    centre, half = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
    signs = np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)])
    corners = data.geom_xpos[g] + (centre + signs * half) @ data.geom_xmat[g].reshape(3, 3).T
    return float(corners[:, 2].min())


def randomise(model: mujoco.MjModel, nominal: mujoco.MjModel, name: str, kind: KindSpec,
              rng: np.random.Generator) -> None:
    """Restore ``name``'s friction and mass from ``nominal``, then scale them randomly."""
    body = model.body(name).id
    geoms = np.flatnonzero(model.geom_bodyid == body)
    model.geom_friction[geoms] = nominal.geom_friction[geoms]
    model.geom_friction[geoms, 0] *= rng.uniform(*kind.friction_scale, size=len(geoms))
    scale = rng.uniform(*kind.mass_scale)
    model.body_mass[body] = nominal.body_mass[body] * scale
    model.body_inertia[body] = nominal.body_inertia[body] * scale
