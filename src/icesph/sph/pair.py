r"""The stress tensor of one pair in Eq. 6, shared by every pass that needs a pair force.

:math:`T_{ij} = S_i + S_j + f_{ij}^n (R_i + R_j)` with :math:`S = \sigma B / \rho^2` (B the correction matrix
when ``kernel_correction``, else I), :math:`f_{ij} = W_{ij}/W(\Delta d, h)` and the artificial stress R.
The pair force on i is :math:`m_i m_j T_{ij} \nabla_i W_{ij}`: the momentum pass, the body-force pass and
the contact test of the rates pass all use this one function, so they agree.

:math:`S` is formed once per particle and step (by the constitutive kernel for the solid, by the dummy
pass for body particles), not once per pair: the pair loop then reads one tensor per neighbour instead of a stress, a correction matrix
and a density and multiplying them. With the artificial stress off (``artificial = False``, compiled in)
the pair loop reads no R at all.
"""

import functools

import warp as wp

from ..types import mat_type, vec_type
from .params import sph_params_type

__all__ = ["pair_terms", "contact_normal_func"]


@functools.cache
def pair_terms(F, kernel_correction: bool, artificial: bool = True):
    M = mat_type(F)
    P = sph_params_type(F)

    @wp.func
    def own_term(sigma: M, rho: F, correction: M) -> M:
        """S_i = sigma_i B_i / rho_i^2."""
        s = sigma / (rho * rho)
        if wp.static(kernel_correction):
            s = s * correction
        return s

    @wp.func
    def pair_tensor(s_i: M, r_i: M, s: wp.array(dtype=M), art_stress: wp.array(dtype=M), j: int, w: F, p: P) -> M:
        """T_ij from particle i's S_i and R_i and particle j's entries of the S and R arrays."""
        t = s_i + s[j]
        if wp.static(artificial):
            f = w * p.inv_w_dx
            fn = F(1.0)
            for _ in range(p.stress_n):
                fn = fn * f
            t = t + fn * (r_i + art_stress[j])
        return t

    return own_term, pair_tensor


@functools.cache
def contact_normal_func(F):
    V = vec_type(F)
    P = sph_params_type(F)

    @wp.func
    def contact_normal(body_normal: V, into_ice: V, p: P) -> V:
        """The normal a frictionless contact pushes along: the body's outward normal at its particle, or with
        ``numerics.contact_normal = "ice"`` the direction into the ice at the touching ice particle, where
        it has one (at its free surface). Zero for a body without frictionless contact."""
        if p.ice_normal != 0 and wp.dot(body_normal, body_normal) > F(0.0):
            if wp.dot(into_ice, into_ice) > F(0.0):
                return into_ice
        return body_normal

    return contact_normal
