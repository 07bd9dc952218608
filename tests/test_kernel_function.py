"""Cubic B-spline: normalisation and gradient consistency, through the device functions the solver uses."""

import math

import numpy as np
import pytest
import warp as wp

from icesph.sph.kernel_function import cubic_spline, kernel_normalisation
from icesph.types import vec_type

F = wp.float64
V = vec_type(F)
K = cubic_spline(F)


@wp.kernel
def _eval(r: wp.array(dtype=F), inv_h: F, norm: F, w: wp.array(dtype=F), dw: wp.array(dtype=F)):
    i = wp.tid()
    w[i] = K.w(r[i], inv_h, norm)
    dw[i] = K.dwdr(r[i], inv_h, norm)


def _kernel(r, h, dim, device):
    r_d = wp.array(np.asarray(r, dtype=np.float64), dtype=F, device=device)
    w = wp.zeros(len(r), dtype=F, device=device)
    dw = wp.zeros(len(r), dtype=F, device=device)
    wp.launch(_eval, len(r), inputs=[r_d, F(1.0 / h), F(kernel_normalisation(dim, h))], outputs=[w, dw], device=device)
    return w.numpy(), dw.numpy()


@pytest.mark.parametrize("dim", [2, 3])
def test_normalisation_and_derivative(dim, device):
    # integral of W over the plane/space is 1; a midpoint rule on 20000 radial cells is exact to ~1e-8
    h = 0.7
    edges = np.linspace(0.0, 2.0 * h, 20001)
    r = 0.5 * (edges[1:] + edges[:-1])
    w, dw = _kernel(r, h, dim, device)
    shell = 2.0 * math.pi * r if dim == 2 else 4.0 * math.pi * r * r
    assert abs(np.sum(w * shell) * (edges[1] - edges[0]) - 1.0) < 1e-6
    # dW/dr against a central difference of W (the kernel is C2, so the difference is O(dr^2) ~ 1e-9)
    eps = 1e-6
    wp_, _ = _kernel(r + eps, h, dim, device)
    wm, _ = _kernel(np.abs(r - eps), h, dim, device)
    assert np.max(np.abs((wp_ - wm) / (2 * eps) - dw)) < 1e-6 * np.max(np.abs(dw))
    # compact support: zero at and beyond 2h
    w_out, dw_out = _kernel(np.array([2.0 * h, 2.5 * h]), h, dim, device)
    assert np.all(w_out == 0.0) and np.all(dw_out == 0.0)


@pytest.mark.parametrize("dim", [2, 3])
def test_lattice_gradient_consistency(dim, device):
    # On a regular lattice, sum_j V_j W_ij ~ 1 and sum_j V_j (x_j - x_i) (x) grad_i W_ij = I (the conditions
    # for zeroth- and first-order consistency). With h = 2 dx the lattice quadrature is accurate to ~1e-3;
    # a wrong normalisation constant or a sign error in dW/dr misses by O(1).
    dx, h = 1.0, 2.0
    rng = np.arange(-5, 6) * dx
    grids = np.meshgrid(*([rng] * dim), indexing="ij")
    pts = np.stack([g.ravel() for g in grids], axis=1)
    r = np.linalg.norm(pts, axis=1)
    keep = (r > 0) & (r < 2 * h)
    pts, r = pts[keep], r[keep]
    w, dw = _kernel(r, h, dim, device)
    vol = dx**dim
    w0, _ = _kernel(np.array([1e-300]), h, dim, device)
    assert abs(vol * (w.sum() + w0[0]) - 1.0) < 2e-3
    grad_i = (dw / r)[:, None] * (-pts)  # grad_i W_ij = dW/dr (x_i - x_j)/r with x_i = 0
    m = vol * np.einsum("ja,jb->ab", pts, grad_i)
    assert np.max(np.abs(m - np.eye(dim))) < 2e-3
