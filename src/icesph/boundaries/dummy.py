r"""Dummy-particle stress by interpolation from the solid (paper Eq. 9).

.. math::  \sigma_d = \frac{\sum_{j \in \text{solid}} \sigma_j W_{dj}}{\sum_{j \in \text{solid}} W_{dj}}

Only solid neighbours (indices below ``solid_count``) contribute. A dummy particle with no solid neighbour keeps a zero stress. Its density is the reference density, its
velocity its body's; its artificial stress is formed from the interpolated stress like a solid particle's, and
its pair-force term :math:`S = \sigma/\rho^2` (:mod:`icesph.sph.pair`) here too.
"""

import functools

import warp as wp

from ..sph.artificial_stress import artificial_stress_func
from ..sph.kernel_function import cubic_spline
from ..sph.params import sph_params_type
from ..neighbors.access import neighbor_access, neighbor_struct
from ..types import mat_type, vec_type

__all__ = ["dummy_stress_kernel"]


@functools.cache
def dummy_stress_kernel(dim: int, F, search: str = "list"):
    V, M = vec_type(F), mat_type(F)
    P = sph_params_type(F)
    kern = cubic_spline(F)
    art = artificial_stress_func(dim, F)
    NB = neighbor_struct(F)
    nb_home, nb_ref, nb_span, nb_pick = neighbor_access(dim, F, search)

    @wp.kernel(module="unique", enable_backward=False)
    def dummy_stress(
        tid_offset: int,
        x: wp.array(dtype=V),
        rho: wp.array(dtype=F),
        nbr: NB,
        solid_count: int,
        p: P,
        # outputs
        sigma: wp.array(dtype=M),
        art_stress: wp.array(dtype=M),
        stress_term: wp.array(dtype=M),
    ):
        i = wp.tid() + tid_offset
        xi = x[i]
        acc = M()
        wsum = F(0.0)
        nb_ci = nb_home(nbr, i)
        nb_xri = nb_ref(nbr, i)
        for nb_g in range(nbr.groups):
            nb_span_g = nb_span(nbr, i, nb_ci, nb_g)
            for k in range(nb_span_g[0], nb_span_g[1]):
                j = nb_pick(nbr, i, nb_xri, nb_ci, nb_g, k)
                if j < 0:
                    continue
                if j < solid_count:
                    w = kern.w(wp.length(xi - x[j]), p.inv_h, p.kernel_norm)
                    acc += w * sigma[j]
                    wsum += w
        s = M()
        if wsum > F(0.0):
            s = acc / wsum
        sigma[i] = s
        stress_term[i] = s / (rho[i] * rho[i])  # S = sigma B / rho^2 with B = I: dummies enter uncorrected
        if p.stress_eps > F(0.0):
            art_stress[i] = art(s, rho[i], p.stress_eps)

    return dummy_stress
