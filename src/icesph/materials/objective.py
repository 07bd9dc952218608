r"""Objective (Jaumann) stress rate helpers shared by every material.

With :math:`L = \nabla v` (:math:`L_{ab} = \partial v_a / \partial x_b`), the rate of deformation is
:math:`D = (L + L^T)/2` and the spin :math:`\Omega = (L - L^T)/2`. The Jaumann rate
:math:`\overset{\nabla}{\sigma} = \dot\sigma - \Omega\sigma + \sigma\Omega` is what the constitutive law
gives, so the material time derivative is :math:`\dot\sigma = \overset{\nabla}{\sigma} + \Omega\sigma - \sigma\Omega`.
A rigid rotation (:math:`D = 0`) then rotates the stress with the body: :math:`\sigma(t) = R\sigma_0R^T`.
"""

import functools

import warp as wp

from ..types import DeviceFunctions, mat_type

__all__ = ["objective_helpers"]


@functools.cache
def objective_helpers(F):
    M = mat_type(F)

    @wp.func
    def sym(a: M) -> M:
        return F(0.5) * (a + wp.transpose(a))

    @wp.func
    def skew(a: M) -> M:
        return F(0.5) * (a - wp.transpose(a))

    @wp.func
    def jaumann_spin_term(sigma: M, grad_v: M) -> M:
        """:math:`\\Omega\\sigma - \\sigma\\Omega`, the part of :math:`\\dot\\sigma` that rotates the stress."""
        omega = skew(grad_v)
        return omega * sigma - sigma * omega

    @wp.func
    def hooke_trial(sigma: M, grad_v: M, dt: F, shear_modulus: F, bulk_modulus: F) -> M:
        """sigma + dt (Hooke(D) + Omega sigma - sigma Omega): the elastic (trial) stress after one step."""
        d = sym(grad_v)
        tr = wp.trace(d)
        eye = wp.identity(n=3, dtype=F)
        rate = F(2.0) * shear_modulus * (d - tr / F(3.0) * eye) + bulk_modulus * tr * eye
        return sigma + dt * (rate + jaumann_spin_term(sigma, grad_v))

    @wp.func
    def elastic_energy(sigma: M, shear_modulus: F, bulk_modulus: F) -> F:
        """Stored elastic energy per volume, s:s / 4G + tr(sigma)^2 / 18K [J/m^3]."""
        tr = wp.trace(sigma)
        s = sigma - tr / F(3.0) * wp.identity(n=3, dtype=F)
        return wp.ddot(s, s) / (F(4.0) * shear_modulus) + tr * tr / (F(18.0) * bulk_modulus)

    return DeviceFunctions(sym=sym, skew=skew, jaumann_spin_term=jaumann_spin_term, hooke_trial=hooke_trial,
                           elastic_energy=elastic_energy)
