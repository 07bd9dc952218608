"""Hypoelastic Hooke/Jaumann law through a wrapper kernel of the solver's own device function."""

import math

import numpy as np
import pytest
import warp as wp

from icesph.materials import LinearElastic
from icesph.materials.elastic import elastic_device
from icesph.types import mat_type

F = wp.float64
M = mat_type(F)
DEV = elastic_device(F)


@wp.kernel
def _integrate(sigma: wp.array(dtype=M), grad_v: wp.array(dtype=M), dt: F, steps: int, p: DEV.Params):
    i = wp.tid()
    s = sigma[i]
    for _ in range(steps):
        s, e = DEV.update(s, F(0.0), grad_v[i], dt, p)
    sigma[i] = s


def _run(sigma0, grad_v, dt, steps, mat, device):
    s = wp.array(np.asarray(sigma0, dtype=np.float64)[None], dtype=M, device=device)
    g = wp.array(np.asarray(grad_v, dtype=np.float64)[None], dtype=M, device=device)
    wp.launch(_integrate, 1, inputs=[s, g, F(dt), steps, mat.device_params(F)], device=device)
    return s.numpy()[0]


MAT = LinearElastic(density=1000.0, youngs_modulus=1.0e9, poisson_ratio=0.3)


def test_rigid_rotation_rotates_the_stress(device):
    # A rigid spin about an arbitrary axis (D = 0): sigma(t) = R sigma0 R^T. Explicit integration of the
    # Jaumann rate is first order: the rotation angle error is O(theta dt), so 4000 steps for a quarter
    # turn gives ~4e-4 relative; a law without the spin terms keeps sigma0 (error ~1).
    sigma0 = np.array([[3.0, 1.0, 0.5], [1.0, -2.0, 0.2], [0.5, 0.2, 1.0]]) * 1e6
    axis = np.array([1.0, 2.0, 2.0]) / 3.0
    omega = 2.0  # rad/s
    w = omega * np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    theta = math.pi / 2
    steps = 4000
    got = _run(sigma0, w, theta / omega / steps, steps, MAT, device)
    k = w / omega
    rot = np.eye(3) + math.sin(theta) * k + (1 - math.cos(theta)) * k @ k
    expected = rot @ sigma0 @ rot.T
    assert np.max(np.abs(got - expected)) / np.max(np.abs(sigma0)) < 2e-3
    assert abs(np.trace(got) - np.trace(sigma0)) / np.max(np.abs(sigma0)) < 1e-9  # invariants kept


def test_uniaxial_strain_gives_hooke(device):
    # grad v = diag(e_dot, 0, 0) for time T: sigma_xx = (K + 4G/3) e, sigma_yy = sigma_zz = (K - 2G/3) e
    e_dot, total = 1e-3, 1.0
    got = _run(np.zeros((3, 3)), np.diag([e_dot, 0.0, 0.0]), total / 100, 100, MAT, device)
    k, g = MAT.bulk_modulus, MAT.shear_modulus
    e = e_dot * total
    np.testing.assert_allclose(np.diag(got), [(k + 4 * g / 3) * e, (k - 2 * g / 3) * e, (k - 2 * g / 3) * e], rtol=1e-12)
    assert np.max(np.abs(got - np.diag(np.diag(got)))) < 1e-6


@pytest.mark.parametrize("kwargs", [dict(density=-1.0), dict(poisson_ratio=0.5), dict(youngs_modulus=0.0)])
def test_bad_parameters_raise(kwargs):
    base = dict(density=1000.0, youngs_modulus=1e9, poisson_ratio=0.3) | kwargs
    with pytest.raises(ValueError, match=next(iter(kwargs))):
        LinearElastic(**base)
