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

    return DeviceFunctions(sym=sym, skew=skew, jaumann_spin_term=jaumann_spin_term)
