"""Body shapes and their dummy particles.

Boxes and polygons are filled with particles on the global lattice ``(k + 1/2) dx`` in every direction
(the lattice the ice is laid out on when its box starts at a multiple of dx), keeping only the points
inside the shape whose depth below its surface is less than ``layers * dx``: a shell as thick as the
kernel support needs (3 layers for h = 1.3 dx, support 2.6 dx), however large the body. A disc is instead
made of concentric rings at depths ``(k + 1/2) dx`` with about ``dx`` between neighbours, so its surface is
round at the particle scale: a lattice disc has flat steps, and a beam resting on a step is pinned, not
supported on a roller. In 2D the shapes live in the xy plane; in 3D a disc is a cylinder along z and a
polygon a prism along z, both over ``z_range`` (lattice along z).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Box", "Disc", "Polygon", "shape_particles", "shape_normals"]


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
    """Disc of ``radius`` [m] about ``center`` [m] (3,); in 3D a cylinder along z over ``z_range`` [m]."""

    center: tuple[float, float, float]
    radius: float
    z_range: tuple[float, float] = (0.0, 0.0)

    def bounds(self, dim):
        c = np.asarray(self.center, float)
        lo = np.array([c[0] - self.radius, c[1] - self.radius, self.z_range[0]])
        hi = np.array([c[0] + self.radius, c[1] + self.radius, self.z_range[1]])
        return lo[:dim], hi[:dim]

    def depth(self, x: np.ndarray, dim: int) -> np.ndarray:
        c = np.asarray(self.center, float)
        d = self.radius - np.hypot(x[:, 0] - c[0], x[:, 1] - c[1])
        if dim == 3:
            d = np.minimum(d, np.minimum(x[:, 2] - self.z_range[0], self.z_range[1] - x[:, 2]))
        return d


@dataclass(frozen=True)
class Polygon:
    """Simple polygon in the xy plane with ``vertices`` [m] ((k, 2), either orientation); in 3D a prism
    along z over ``z_range`` [m]."""

    vertices: tuple[tuple[float, float], ...]
    z_range: tuple[float, float] = (0.0, 0.0)

    def bounds(self, dim):
        v = np.asarray(self.vertices, float)
        lo = np.array([*v.min(axis=0), self.z_range[0]])
        hi = np.array([*v.max(axis=0), self.z_range[1]])
        return lo[:dim], hi[:dim]

    def depth(self, x: np.ndarray, dim: int) -> np.ndarray:
        v = np.asarray(self.vertices, float)
        p = x[:, :2]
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
            d = np.minimum(d, np.minimum(x[:, 2] - self.z_range[0], self.z_range[1] - x[:, 2]))
        return d


def _rings(disc: Disc, spacing: float, dim: int, layers: int) -> np.ndarray:
    from ..builder import check_count

    c = np.asarray(disc.center, float)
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
    return np.array([[p[0], p[1], zz] for zz in z for p in xy]).reshape(-1, 3)


def shape_particles(shape, spacing: float, dim: int, layers: int) -> np.ndarray:
    """Particles (k, 3) of ``shape`` down to a depth of ``layers * spacing`` below its surface: rings for a
    disc, lattice points for the other shapes."""
    if isinstance(shape, Disc):
        return _rings(shape, spacing, dim, layers)
    from ..builder import check_count

    lo, hi = shape.bounds(dim)
    ranges = [(int(np.floor(lo[d] / spacing - 0.5)) - 1, int(np.ceil(hi[d] / spacing - 0.5)) + 1) for d in range(dim)]
    check_count([k1 - k0 + 1 for k0, k1 in ranges], spacing)
    axes = [(np.arange(k0, k1 + 1) + 0.5) * spacing for k0, k1 in ranges]
    if dim == 2:
        axes.append(np.zeros(1))
    grid = np.meshgrid(*axes, indexing="ij")
    x = np.stack([g.ravel() for g in grid], axis=1)
    depth = shape.depth(x, dim)
    keep = (depth > 0.0) & (depth < layers * spacing)
    return x[keep]


def shape_normals(shape, x: np.ndarray, spacing: float, dim: int) -> np.ndarray:
    """Outward unit normals (k, 3) of ``shape`` at the particles ``x``: minus the gradient of the depth
    below the surface (central differences over a quarter spacing), i.e. the direction to the nearest
    surface point."""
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

