"""Body shapes and their dummy particles.

Boxes and polygons are filled with particles on the global lattice ``(k + 1/2) dx`` in every direction
(the lattice the ice is laid out on when its box starts at a multiple of dx), keeping only the points
inside the shape whose depth below its surface is less than ``layers * dx``: a shell as thick as the
kernel support needs (3 layers for h = 1.3 dx, support 2.6 dx), however large the body. A disc is instead
made of concentric rings at depths ``(k + 1/2) dx`` with about ``dx`` between neighbours, so its surface is
round at the particle scale: a lattice disc has flat steps, and a beam resting on a step is pinned, not
supported on a roller. In 2D the shapes live in the xy plane; in 3D a disc is a cylinder and a polygon a
prism along ``axis`` (x, y or z; z by default), both over ``z_range`` along that axis (lattice along it),
with their in-plane coordinates taken in cyclic order: (x, y) for an axis along z, (y, z) along x,
(z, x) along y. A closed triangle mesh (a hull) is :class:`icesph.bodies.mesh.TriangleMesh`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Box", "Disc", "Polygon", "shape_particles", "shell_particles", "shape_normals", "plane_axes"]


def plane_axes(axis: str, dim: int) -> tuple[int, int, int]:
    """(first in-plane, second in-plane, axis) coordinate indices of a disc or polygon along ``axis``."""
    if dim == 2 or axis == "z":
        return 0, 1, 2
    if axis == "x":
        return 1, 2, 0
    if axis == "y":
        return 2, 0, 1
    raise ValueError(f"axis must be 'x', 'y' or 'z', got {axis!r}")


@dataclass(frozen=True)
class Box:
    """Axis-aligned box from ``lo`` to ``hi`` [m], (3,) each (z ignored in 2D)."""

    lo: tuple[float, float, float]
    hi: tuple[float, float, float]

    def bounds(self, dim):
        return np.asarray(self.lo, float)[:dim], np.asarray(self.hi, float)[:dim]

    def depth(self, x: np.ndarray, dim: int) -> np.ndarray:
        lo, hi = self.bounds(dim)
        return np.min(np.minimum(x[:, :dim] - lo, hi - x[:, :dim]), axis=1)


@dataclass(frozen=True)
class Disc:
    """Disc of ``radius`` [m] about ``center`` [m] (3,); in 3D a cylinder along ``axis`` over ``z_range`` [m]
    (the extent along that axis)."""

    center: tuple[float, float, float]
    radius: float
    z_range: tuple[float, float] = (0.0, 0.0)
    axis: str = "z"

    def bounds(self, dim):
        a, b, c = plane_axes(self.axis, dim)
        ctr = np.asarray(self.center, float)
        lo, hi = np.zeros(3), np.zeros(3)
        lo[[a, b]], hi[[a, b]] = ctr[[a, b]] - self.radius, ctr[[a, b]] + self.radius
        lo[c], hi[c] = self.z_range
        return lo[:dim], hi[:dim]

    def depth(self, x: np.ndarray, dim: int) -> np.ndarray:
        a, b, c = plane_axes(self.axis, dim)
        ctr = np.asarray(self.center, float)
        d = self.radius - np.hypot(x[:, a] - ctr[a], x[:, b] - ctr[b])
        if dim == 3:
            d = np.minimum(d, np.minimum(x[:, c] - self.z_range[0], self.z_range[1] - x[:, c]))
        return d


@dataclass(frozen=True)
class Polygon:
    """Simple polygon with ``vertices`` [m] ((k, 2), either orientation) in the plane normal to ``axis`` (the
    xy plane by default); in 3D a prism along ``axis`` over ``z_range`` [m] (the extent along that axis)."""

    vertices: tuple[tuple[float, float], ...]
    z_range: tuple[float, float] = (0.0, 0.0)
    axis: str = "z"

    def bounds(self, dim):
        a, b, c = plane_axes(self.axis, dim)
        v = np.asarray(self.vertices, float)
        lo, hi = np.zeros(3), np.zeros(3)
        lo[[a, b]], hi[[a, b]] = v.min(axis=0), v.max(axis=0)
        lo[c], hi[c] = self.z_range
        return lo[:dim], hi[:dim]

    def depth(self, x: np.ndarray, dim: int) -> np.ndarray:
        ia, ib, ic = plane_axes(self.axis, dim)
        v = np.asarray(self.vertices, float)
        p = x[:, [ia, ib]]
        a, b = v, np.roll(v, -1, axis=0)
        # distance to every edge
        ab = b - a
        t = np.clip(np.einsum("nkd,kd->nk", p[:, None, :] - a[None], ab) / np.einsum("kd,kd->k", ab, ab), 0.0, 1.0)
        closest = a[None] + t[..., None] * ab[None]
        dist = np.min(np.linalg.norm(p[:, None, :] - closest, axis=2), axis=1)
        # even-odd rule for inside
        inside = np.zeros(len(p), dtype=bool)
        for (x1, y1), (x2, y2) in zip(a, b):
            crosses = (y1 > p[:, 1]) != (y2 > p[:, 1])
            with np.errstate(divide="ignore", invalid="ignore"):
                xc = x1 + (p[:, 1] - y1) * (x2 - x1) / (y2 - y1)
            inside ^= crosses & (p[:, 0] < xc)
        d = np.where(inside, dist, -dist)
        if dim == 3:
            d = np.minimum(d, np.minimum(x[:, ic] - self.z_range[0], self.z_range[1] - x[:, ic]))
        return d


def _rings(disc: Disc, spacing: float, dim: int, layers: int) -> np.ndarray:
    from ..builder import check_count

    ia, ib, ic = plane_axes(disc.axis, dim)
    c = np.asarray(disc.center, float)[[ia, ib]]
    check_count([int(2 * np.pi * disc.radius / spacing) + 1, layers], spacing)
    pts = []
    for k in range(layers):
        r = disc.radius - (k + 0.5) * spacing
        if r <= 0.25 * spacing:
            if r > -0.5 * spacing:
                pts.append(c[None, :2])
            break
        count = max(2, 2 * int(round(np.pi * r / spacing)))  # even: a point at the top and at the bottom
        angle = 0.5 * np.pi + 2.0 * np.pi * np.arange(count) / count
        pts.append(np.stack([c[0] + r * np.cos(angle), c[1] + r * np.sin(angle)], axis=1))
    xy = np.concatenate(pts) if pts else np.zeros((0, 2))
    if dim == 2:
        return np.column_stack([xy, np.zeros(len(xy))])
    z0, z1 = disc.z_range
    z = (np.arange(int(np.floor(z0 / spacing - 0.5)), int(np.ceil(z1 / spacing - 0.5)) + 1) + 0.5) * spacing
    z = z[(z > z0) & (z < z1)]
    out = np.zeros((len(z) * len(xy), 3))
    out[:, ia] = np.tile(xy[:, 0], len(z))
    out[:, ib] = np.tile(xy[:, 1], len(z))
    out[:, ic] = np.repeat(z, len(xy))
    return out


def shape_particles(shape, spacing: float, dim: int, layers: int) -> np.ndarray:
    """Particles (k, 3) of ``shape`` down to a depth of ``layers * spacing`` below its surface: rings for a
    disc, lattice points for the other shapes."""
    if isinstance(shape, Disc):
        return _rings(shape, spacing, dim, layers)
    return _lattice_band(shape, spacing, dim, 0.0, layers * spacing)


def shell_particles(shape, spacing: float, dim: int, layers: int, reach: float = 0.0,
                    coarse_spacing: float | None = None) -> tuple[np.ndarray, np.ndarray, float]:
    """A body's shell for the ice and the water: ``layers`` at ``spacing`` (the ice's support), deepened to at
    least ``reach`` [m] (the water's, 2 h_w) by lattice points at ``coarse_spacing`` (the water's spacing;
    default ``spacing``) whose depth below the surface is from ``layers * spacing`` on. The ice never
    reaches the coarse part, and the water's kernel sums take each particle's own volume, so a hull as deep
    as the water reaches costs a few coarse layers, not ``reach / spacing`` fine ones. Returns the positions
    (k, 3), each particle's spacing (k,) [m] (its volume is spacing^dim) and the shell's depth [m]. A disc
    keeps its rings at ``spacing`` all the way down."""
    fine = layers * spacing
    if reach <= fine + 1e-9 * spacing:
        x = shape_particles(shape, spacing, dim, layers)
        return x, np.full(len(x), float(spacing)), fine
    coarse = float(coarse_spacing or spacing)
    if isinstance(shape, Disc):
        n = int(np.ceil(reach / spacing - 1e-9))
        x = _rings(shape, spacing, dim, n)
        return x, np.full(len(x), float(spacing)), n * spacing
    depth = fine + int(np.ceil((reach - fine) / coarse - 1e-9)) * coarse
    x = _lattice_band(shape, spacing, dim, 0.0, fine)
    xc = _lattice_band(shape, coarse, dim, fine, depth)
    return (np.concatenate([x, xc]), np.concatenate([np.full(len(x), float(spacing)), np.full(len(xc), coarse)]),
            depth)


def _lattice_band(shape, spacing: float, dim: int, d_lo: float, d_hi: float) -> np.ndarray:
    """The lattice points ``(k + 1/2) spacing`` inside ``shape`` whose depth below its surface is in
    (0, d_hi) for ``d_lo = 0`` (a point on the surface is not inside), else in [d_lo, d_hi): bands that meet
    at ``d_lo`` share no point and leave none out."""
    from ..builder import check_count

    lo, hi = shape.bounds(dim)
    ranges = [(int(np.floor(lo[d] / spacing - 0.5)) - 1, int(np.ceil(hi[d] / spacing - 0.5)) + 1) for d in range(dim)]
    check_count([k1 - k0 + 1 for k0, k1 in ranges], spacing)
    axes = [(np.arange(k0, k1 + 1) + 0.5) * spacing for k0, k1 in ranges]
    if dim == 2:
        axes.append(np.zeros(1))
    grid = np.meshgrid(*axes, indexing="ij")
    x = np.stack([g.ravel() for g in grid], axis=1)
    if hasattr(shape, "signed_depth"):  # a mesh: ask for the sign only near the surface
        depth = shape.signed_depth(x, d_hi + spacing)[0]
    else:
        depth = shape.depth(x, dim)
    keep = ((depth > 0.0) if d_lo == 0.0 else (depth >= d_lo)) & (depth < d_hi)
    return x[keep]


def shape_normals(shape, x: np.ndarray, spacing: float, dim: int) -> np.ndarray:
    """Outward unit normals (k, 3) of ``shape`` at the particles ``x``: minus the gradient of the depth
    below the surface (central differences over a quarter spacing), i.e. the direction to the nearest
    surface point."""
    if hasattr(shape, "normals"):
        return shape.normals(x)
    step = 0.25 * spacing
    grad = np.zeros((len(x), 3))
    for d in range(dim):
        e = np.zeros(3)
        e[d] = step
        grad[:, d] = (shape.depth(x + e, dim) - shape.depth(x - e, dim)) / (2 * step)
    n = -grad
    norm = np.linalg.norm(n, axis=1)
    n[norm > 0] /= norm[norm > 0, None]
    return n

