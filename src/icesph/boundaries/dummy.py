r"""Dummy-particle stress by interpolation from the solid (paper Eq. 9).

.. math::  \sigma_d = \frac{\sum_{j \in \text{solid}} \sigma_j W_{dj}}{\sum_{j \in \text{solid}} W_{dj}}

Only solid neighbours (indices below ``solid_count``) contribute. A dummy particle with no solid neighbour keeps a zero stress; one whose reach held no solid particle at the neighbour list's last build (most of a hull's and a tank's, :func:`icesph.neighbors.access.meets_solid_func`) does not walk its neighbours at all. Its density is the reference density, its
velocity its body's; its artificial stress is formed from the interpolated stress like a solid particle's, and
its pair-force term :math:`S = \sigma/\rho^2` (:mod:`icesph.sph.pair`) here too. What the dummies show the
water (the pressure of Adami et al. 2012, pair by pair) is :mod:`icesph.boundaries.wall_pressure`.
"""

import functools

import warp as wp

from ..neighbors.access import meets_solid_func, neighbor_access, neighbor_struct
from ..sph.artificial_stress import artificial_stress_func
from ..sph.kernel_function import cubic_spline
from ..sph.params import Features, sph_params_type
from ..sph.work import work_struct
from ..state import fields_struct, particles_struct
from ..types import mat_type

__all__ = ["dummy_stress_kernel"]


@functools.cache
def dummy_stress_kernel(f: Features):
    """Over the dummies (``[strained_count, body_end)``)."""
    F = f.F
    M = mat_type(F)
    P = sph_params_type(F)
    PR, FL, WK = particles_struct(F), fields_struct(F), work_struct(F)
    kern = cubic_spline(F)
    art = artificial_stress_func(f.dim, F)
    NB = neighbor_struct(F)
    nb_home, nb_ref, nb_span, nb_pick = neighbor_access(f.dim, F, f.search, f.multires)
    nb_meets_solid = meets_solid_func(F)

    @wp.kernel(module="unique", enable_backward=False)
    def dummy_stress(
        tid_offset: int,
        pr: PR,
        nbr: NB,
        p: P,
        # outputs (s: the state whose dummies get their stress, at its positions)
        s: FL,
        w: WK,
    ):
        i = wp.tid() + tid_offset
        xi = s.x[i]
        acc = M()
        wsum = F(0.0)
        nb_ci = nb_home(nbr, i)
        nb_xri = nb_ref(nbr, i)
        nb_groups = nbr.groups
        if not nb_meets_solid(nbr, i):  # no solid particle within reach: nothing to take, the stress is zero
            nb_groups = 0
        for nb_g in range(nb_groups):
            nb_span_g = nb_span(nbr, i, nb_ci, nb_g)
            for k in range(nb_span_g[0], nb_span_g[1]):
                j = nb_pick(nbr, i, nb_xri, nb_ci, nb_g, k)
                if j < 0:
                    continue
                if j < pr.solid_count:
                    wk = kern.w(wp.length(xi - s.x[j]), p.inv_h, p.kernel_norm)
                    acc += wk * s.stress[j]
                    wsum += wk
        sig = M()
        if wsum > F(0.0):
            sig = acc / wsum
        s.stress[i] = sig
        w.stress_term[i] = sig / (s.rho[i] * s.rho[i])  # S = sigma B / rho^2 with B = I: dummies enter uncorrected
        if wp.static(f.artificial):
            w.art_stress[i] = art(sig, s.rho[i], p.stress_eps)

    return dummy_stress
