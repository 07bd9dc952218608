"""The bodies of a case file (``[[bodies]]``, validated by :mod:`icesph.config.schema`) as shapes and bodies
of a :class:`~icesph.builder.ModelBuilder`."""

from ..errors import CaseError
from ..state import Body
from .mesh import TriangleMesh, load_mesh
from .shapes import Box, Disc, Polygon, shape_normals, shape_particles

__all__ = ["shape_from_config", "add_bodies"]


def shape_from_config(s, key: str = "shape", dim: int = 3):
    """The shape object of a validated ``[bodies.shape]`` table (``key`` names it in errors)."""
    if s.type == "box":
        return Box(tuple(s.lo), tuple(s.hi))
    if s.type == "disc":
        return Disc(tuple(s.center), s.radius, tuple(s.z_range), s.axis)
    if s.type == "polygon":
        return Polygon(tuple(tuple(v) for v in s.vertices), tuple(s.z_range), s.axis)
    if dim != 3:
        raise CaseError(f"{key}.type = {s.type!r}: a {s.type} body needs case.dimension = 3")
    if s.type == "mesh":
        try:
            return load_mesh(s.file, scale=s.scale, rotation_deg=s.rotation_deg, translate=s.translate,
                             label=f"{key}.file = {s.file!r}")
        except ValueError as e:
            raise CaseError(str(e)) from None
    from .hull import HullParameters, hull_mesh

    params = HullParameters.model_validate({k: v for k, v in s.model_dump().items() if k != "translate"})
    return TriangleMesh.from_trimesh(hull_mesh(params), label=f"{key} (hull)", translate=s.translate)


def add_bodies(builder, bodies) -> None:
    """Add the ``[[bodies]]`` of a case to ``builder``; a shape with no lattice point inside is an error."""
    for k, b in enumerate(bodies):
        shape = shape_from_config(b.shape, f"bodies.{k}.shape", builder.dim)
        x = shape_particles(shape, builder.spacing, builder.dim, b.layers)
        if len(x) == 0:
            raise CaseError(f"bodies.{k}.shape ({b.name!r}): no particle of spacing {builder.spacing} m fits inside")
        reference = tuple(b.moment_reference) if b.moment_reference is not None else tuple(x.mean(axis=0))
        body = Body(name=b.name, velocity=tuple(b.velocity), motion=tuple(tuple(r) for r in b.motion),
                    contact=b.contact, friction_coefficient=b.friction_coefficient, moment_reference=reference)
        surface = (shape.vertices, shape.faces) if isinstance(shape, TriangleMesh) else None
        builder.add_body(body, x, shape_normals(shape, x, builder.spacing, builder.dim), surface, shape=shape,
                         thickness=b.layers * builder.spacing)
