r"""Bodies from a triangle mesh (STL, OBJ, PLY): a ship hull, a cone, a leg of a structure.

The mesh is read with trimesh (it reads all three formats, and tells open, inconsistently wound and
inside-out surfaces apart) and checked before any particle is made:

* degenerate (zero-area) and duplicate faces are dropped, with a warning that says how many;
* faces wound against their neighbours are turned, and a surface wound inwards (negative volume) is
  inverted, each with a warning;
* an open surface (edges with only one face) or one that encloses no volume is an error naming the file.

The particles are the points of the global lattice :math:`(k + \tfrac12)\Delta x` inside the surface whose
depth below it is less than ``layers`` spacings (as for the other shapes, :mod:`icesph.bodies.shapes`).
Depth and outward normal come from the signed distance to the mesh, by Warp's mesh queries (a BVH over the
triangles, on the CPU or a GPU): the distance to the closest point on the surface, and the unit vector from
that point to the particle's outside, which is the gradient of the distance. The sign is the angle-weighted
pseudo-normal's at the closest point, exact for the closed, consistently wound surfaces that loading
guarantees; Warp's generalised winding number would also tolerate leaks but costs ten times as much
(measured on the 288k-triangle hull: 37 s against 3.3 s for 5e5 points). The query is bounded by the
shell's depth, so the fill costs one short closest-point search per lattice point of the bounding box.
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import warp as wp

__all__ = ["TriangleMesh", "load_mesh", "rotation_matrix", "MeshWarning"]


class MeshWarning(UserWarning):
    """A mesh was repaired on loading (the message says what was done)."""


def rotation_matrix(rotation_deg) -> np.ndarray:
    """The rotation by ``rotation_deg`` = (rx, ry, rz) [deg] about the fixed x, then y, then z axis."""
    rx, ry, rz = (math.radians(a) for a in rotation_deg)
    cx, sx, cy, sy, cz, sz = math.cos(rx), math.sin(rx), math.cos(ry), math.sin(ry), math.cos(rz), math.sin(rz)
    mx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    my = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    mz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return mz @ my @ mx


def _checked(mesh, label: str):
    """``mesh`` (a trimesh.Trimesh) repaired where that is safe; ValueError where it is not."""
    import trimesh.repair

    if len(mesh.faces) == 0:
        raise ValueError(f"{label}: the mesh has no triangles")
    repairs = []
    keep = mesh.nondegenerate_faces(height=1e-12 * max(float(mesh.scale), 1e-300)) & mesh.unique_faces()
    if not keep.all():
        repairs.append(f"dropped {int((~keep).sum())} degenerate or duplicate triangle(s)")
        mesh.update_faces(keep)
        mesh.remove_unreferenced_vertices()
    mesh.merge_vertices()
    if len(mesh.faces) == 0:
        raise ValueError(f"{label}: every triangle of the mesh is degenerate")
    if not mesh.is_watertight:
        _, uses = np.unique(mesh.edges_sorted, axis=0, return_counts=True)
        if np.any(uses == 1):
            raise ValueError(f"{label}: the mesh is open ({int(np.sum(uses == 1))} edge(s) belong to one triangle "
                             f"only); expected a closed, watertight surface")
        raise ValueError(f"{label}: the mesh is not a closed manifold ({int(np.sum(uses > 2))} edge(s) belong to "
                         f"more than two triangles); expected a closed, watertight surface")
    if not mesh.is_winding_consistent:
        trimesh.repair.fix_winding(mesh)
        repairs.append("turned triangles wound against their neighbours")
    with np.errstate(invalid="ignore", divide="ignore"):  # trimesh divides by a zero volume for its centroid
        volume = float(mesh.volume)
    if not abs(volume) > 1e-12 * float(mesh.scale) ** 3:
        raise ValueError(f"{label}: the mesh encloses no volume")
    if volume < 0:
        mesh.invert()
        repairs.append("inverted the surface, which was wound inwards (negative volume)")
    if repairs:
        warnings.warn(f"{label}: " + "; ".join(repairs), MeshWarning, stacklevel=3)
    return mesh


def load_mesh(path, *, scale=1.0, rotation_deg=(0.0, 0.0, 0.0), translate=(0.0, 0.0, 0.0), label=None):
    """Read a mesh file, check and repair it (module docstring), then scale (a number or (3,)), rotate
    (:func:`rotation_matrix`) and translate it [m]; returns a :class:`TriangleMesh`. ValueError with a
    one-line message naming the file (or ``label``) on a missing, unreadable or unusable mesh."""
    import trimesh

    path = Path(path)
    label = label or str(path)
    if not path.is_file():
        raise ValueError(f"{label}: no such file")
    try:
        mesh = trimesh.load(path, force="mesh", process=False)
    except Exception as e:  # trimesh raises many kinds for a broken file
        raise ValueError(f"{label}: not a readable STL, OBJ or PLY mesh ({type(e).__name__}: {e})") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise ValueError(f"{label}: the file holds no triangles")
    return TriangleMesh.from_trimesh(mesh, label=label, scale=scale, rotation_deg=rotation_deg, translate=translate)


@functools.cache
def _sdf_kernel():
    @wp.kernel(module="unique")
    def signed_distance(
        mesh: wp.uint64,
        points: wp.array(dtype=wp.vec3),
        max_dist: float,
        # outputs
        depth: wp.array(dtype=float),
        normal: wp.array(dtype=wp.vec3),
    ):
        i = wp.tid()
        p = points[i]
        # the sign by the mesh's winding number: the closest face's normal (mesh_query_point_sign_normal)
        # called points several centimetres outside a hull's stem and flare inside
        q = wp.mesh_query_point_sign_winding_number(mesh, p, max_dist, 2.0, 0.5)
        if not q.result:
            depth[i] = -1.0e30  # farther than max_dist from the surface, inside or out
            return
        cp = wp.mesh_eval_position(mesh, q.face, q.u, q.v)
        d = wp.length(p - cp)
        depth[i] = -q.sign * d
        if d > 0.0:
            normal[i] = (q.sign / d) * (p - cp)
        else:
            normal[i] = wp.mesh_eval_face_normal(mesh, q.face)

    return signed_distance


@dataclass(frozen=True, eq=False)
class TriangleMesh:
    """A closed, outward-wound triangle surface as a body shape (3D only). vertices [m], (k, 3); faces,
    (m, 3) vertex indices; ``label`` names it in messages."""

    vertices: np.ndarray
    faces: np.ndarray
    label: str = "mesh"
    _wp: dict = field(default_factory=dict, repr=False)

    @classmethod
    def from_trimesh(cls, mesh, *, label="mesh", scale=1.0, rotation_deg=(0.0, 0.0, 0.0), translate=(0.0, 0.0, 0.0)):
        mesh = _checked(mesh.copy(), label)
        s = np.broadcast_to(np.asarray(scale, dtype=float), (3,))
        if not np.all(s > 0):
            raise ValueError(f"{label}: scale {scale!r} must be positive")
        v = (np.asarray(mesh.vertices, float) * s) @ rotation_matrix(rotation_deg).T + np.asarray(translate, float)
        return cls(vertices=v, faces=np.asarray(mesh.faces, dtype=np.int32), label=label)

    def trimesh(self):
        import trimesh

        return trimesh.Trimesh(self.vertices, self.faces, process=False)

    def _warp_mesh(self):
        if "mesh" not in self._wp:
            self._wp["mesh"] = wp.Mesh(
                points=wp.array(self.vertices.astype(np.float32), dtype=wp.vec3, device="cpu"),
                indices=wp.array(self.faces.ravel(), dtype=wp.int32, device="cpu"),
                support_winding_number=True,
            )
        return self._wp["mesh"]

    @property
    def surface_tolerance(self) -> float:
        """Distances below this are on the surface [m]: the BVH holds float32 positions, good to a few units
        of float32 rounding of the largest coordinate (a lattice point on a face, e.g. on a deck at a
        multiple of half a spacing, then counts as on it, as it would for a built-in box, not as inside)."""
        return 8.0 * float(np.finfo(np.float32).eps) * float(np.abs(self.vertices).max())

    def bounds(self, dim):
        if dim != 3:
            raise ValueError(f"{self.label}: a mesh body needs case.dimension = 3")
        return self.vertices.min(axis=0), self.vertices.max(axis=0)

    def signed_depth(self, x: np.ndarray, max_depth: float) -> tuple[np.ndarray, np.ndarray]:
        """Depth below the surface [m] (positive inside, negative outside; -1e30 beyond ``max_depth`` of the
        surface) and the outward unit normal (gradient of the distance) at the points ``x`` (n, 3)."""
        from .._warp import init

        init()
        x = np.asarray(x, dtype=float).reshape(-1, 3)
        n = len(x)
        depth = wp.zeros(max(n, 1), dtype=float, device="cpu")
        normal = wp.zeros(max(n, 1), dtype=wp.vec3, device="cpu")
        if n:
            pts = wp.array(x.astype(np.float32), dtype=wp.vec3, device="cpu")
            wp.launch(_sdf_kernel(), n, inputs=[self._warp_mesh().id, pts, float(max_depth)],
                      outputs=[depth, normal], device="cpu")
        d = depth.numpy()[:n].astype(float)
        d[np.abs(d) < self.surface_tolerance] = 0.0
        return d, normal.numpy()[:n].astype(float)

    def depth(self, x: np.ndarray, dim: int, max_depth: float | None = None) -> np.ndarray:
        if max_depth is None:
            max_depth = float(np.linalg.norm(np.ptp(self.vertices, axis=0)))
        return self.signed_depth(x, max_depth)[0]

    def normals(self, x: np.ndarray) -> np.ndarray:
        return self.signed_depth(x, float(np.linalg.norm(np.ptp(self.vertices, axis=0))))[1]
