"""The per-particle constitutive update: one kernel that calls a material's device function.

The material is a small pure function ``update(sigma, eps_p, grad_v, dt, params) -> (sigma, eps_p)``; this launcher owns
the array indexing, so laws never see a neighbour loop. It also forms the artificial stress of each solid
particle from its new stress, the pair-force term S = sigma B / rho^2 (:mod:`icesph.sph.pair`), and the
shear stiffness the material has left (for the hourglass control of
:mod:`icesph.sph.momentum`), which the momentum pass needs. The solver passes one array as ``correction``
and ``stress_term``: each thread reads its particle's B there (written by the rates pass) and writes S over it.
"""

import functools

import warp as wp

from ..sph.artificial_stress import artificial_stress_func
from ..sph.pair import pair_terms
from ..sph.params import sph_params_type
from ..types import mat_type

__all__ = ["constitutive_kernel"]


@functools.cache
def constitutive_kernel(dim: int, F, material_device, kernel_correction: bool = True):
    M = mat_type(F)
    P = sph_params_type(F)
    art = artificial_stress_func(dim, F)
    update = material_device.update
    own_term, _ = pair_terms(F, kernel_correction)
    shear_stiffness = material_device.shear_stiffness
    Params = material_device.Params

    @wp.kernel(module="unique", enable_backward=False)
    def constitutive(
        tid_offset: int,
        sigma: wp.array(dtype=M),
        eps_p: wp.array(dtype=F),
        grad_v: wp.array(dtype=M),
        rho_new: wp.array(dtype=F),
        correction: wp.array(dtype=M),
        p: P,
        mp: Params,
        # outputs
        sigma_out: wp.array(dtype=M),
        eps_p_out: wp.array(dtype=F),
        art_stress: wp.array(dtype=M),
        stiffness: wp.array(dtype=F),
        stress_term: wp.array(dtype=M),
    ):
        i = wp.tid() + tid_offset
        s, e = update(sigma[i], eps_p[i], grad_v[i], p.dt, mp)
        sigma_out[i] = s
        stress_term[i] = own_term(s, rho_new[i], correction[i])
        eps_p_out[i] = e
        if p.hourglass > F(0.0):
            stiffness[i] = shear_stiffness(e, mp)
        if p.stress_eps > F(0.0):
            art_stress[i] = art(s, rho_new[i], p.stress_eps)

    return constitutive
