r"""The ice force on each body (paper Eq. 10), as the exact reaction to what the body does to the ice.

For a body particle :math:`d` and its ice neighbours :math:`j` the momentum pass gives the ice particle
:math:`m_j m_d (S_j + S_d + f_{jd}^n (R_j + R_d)) \nabla_j W_{jd}` with :math:`S = \sigma B / \rho^2`
(:mod:`icesph.sph.momentum`). The body receives the opposite,

.. math::  F_b = \sum_{d \in b} m_d \sum_{j \in \text{ice}} m_j \left(S_d + S_j + f_{dj}^n (R_d + R_j)\right)\nabla_d W_{dj},

projected on the body normal and kept only where it pushes for unilateral contact, exactly as the ice
receives it, and with Coulomb friction the reaction :math:`\mu_b |f_n| s_j \hat u_{t,j}` of the friction
the momentum pass gave ice particle j from this pair (its ``friction`` entry :math:`-s_j \hat u_{t,j}`). This is Eq. 10 when the kernel correction and the artificial stress are off, and keeps the momentum of ice
plus bodies in balance when they are on. Each step adds :math:`\Delta t\,F_d` to a per-particle impulse
(each particle owns its entry: no atomics, safe to split over threads); the output step sums it per body
and divides by the time since the last output, so ``<body>_fx`` is the mean force over the output
interval, not one noisy instant.

With water particles the same pass gives each clamp and body particle the water's pair force
(:func:`icesph.sph.fluid.water_pair_func`, with the particle's wall pressure), the exact opposite of what the
water's momentum pass gives the water particles, into a separate impulse (``water_impulse``): the water's load
on each body apart from the ice's (``<body>_water_fx`` ...).
"""

import functools

import warp as wp

from ..boundaries.wall_pressure import wall_pressure_func
from ..neighbors.access import meets_solid_func, neighbor_access, neighbor_struct
from ..sph.fluid import water_pair_func
from ..sph.kernel_function import cubic_spline
from ..sph.pair import contact_normal_func, pair_terms
from ..sph.params import Features, sph_params_type
from ..sph.work import work_struct
from ..state import bodies_struct, fields_struct, particles_struct
from ..types import mat_type, vec_type

__all__ = ["body_impulse_kernel"]


@functools.cache
def body_impulse_kernel(f: Features):
    """Over the clamps and dummies (``[solid_count, body_end)``)."""
    F = f.F
    V, M = vec_type(F), mat_type(F)
    P = sph_params_type(F)
    PR, BD, FL, WK = particles_struct(F), bodies_struct(F), fields_struct(F), work_struct(F)
    kern = cubic_spline(F)
    _, pair_tensor = pair_terms(F, f.kernel_correction, f.artificial)
    contact_normal = contact_normal_func(F)
    water_pair = water_pair_func(F, f.water_kernel, True)
    wall_pressure = wall_pressure_func(F)
    artificial, friction_on, water, substep = f.artificial, f.friction, f.water, f.substep
    NB = neighbor_struct(F)
    nb_home, nb_ref, nb_span, nb_pick = neighbor_access(f.dim, F, f.search, f.multires)
    nb_meets_solid = meets_solid_func(F)

    @wp.kernel(module="unique", enable_backward=False)
    def body_impulse(
        tid_offset: int,
        pr: PR,
        bd: BD,
        s: FL,
        nbr: NB,
        p: P,
        # outputs (out: the state the forces are taken at; s: the step's start, for the water's half-step velocity)
        out: FL,
        w: WK,
    ):
        i = wp.tid() + tid_offset
        solid_count = pr.solid_count
        xi = out.x[i]
        si = w.stress_term[i]
        ri = M()
        if wp.static(artificial):
            ri = w.art_stress[i]
        ni = pr.normal[i]
        frictionless = wp.dot(ni, ni) > F(0.0)
        mu = bd.friction[pr.body[i]]
        acc = V()
        f_water = V()
        mi = pr.mass[i]
        rhoi = out.rho[i]
        g_rel = V()
        core_radius = p.w_core_radius
        if wp.static(water):
            g_rel = p.gravity - bd.acceleration[pr.body[i]]
            if i < pr.strained_count:
                core_radius = p.w_ice_core_radius  # a clamp: the ice held fixed (icesph.sph.fluid.interface_core)
        nb_ci = nb_home(nbr, i)
        nb_xri = nb_ref(nbr, i)
        # a particle whose reach held no ice at the last build takes no ice force: its walk is for the water's
        # pairs only, and with none (no water, or an ice step between the water's) it is skipped
        walk = nb_meets_solid(nbr, i)
        if wp.static(water):
            if p.water_pairs != 0:
                walk = True
        nb_groups = nbr.groups
        if not walk:
            nb_groups = 0
        for nb_g in range(nb_groups):
            nb_span_g = nb_span(nbr, i, nb_ci, nb_g)
            for k in range(nb_span_g[0], nb_span_g[1]):
                j = nb_pick(nbr, i, nb_xri, nb_ci, nb_g, k)
                if j < 0:
                    continue
                if wp.static(water):
                    if j >= pr.body_end:
                        if wp.static(substep):
                            if p.water_pairs == 0:
                                continue  # an ice step between the water's: the water's load comes at its step
                        rhoj = out.rho[j]
                        xij = xi - out.x[j]
                        pj = w.pressure[j - pr.body_end]
                        f_water += water_pair.pressure_force(xij, mi / rhoi, pr.mass[j] / rhoj,
                                                             wall_pressure(pj, rhoj, g_rel, xij), pj, p,
                                                             core_radius)
                        continue
                if j >= solid_count:
                    continue
                xij = xi - out.x[j]
                r2 = wp.dot(xij, xij)
                if r2 >= p.support_sq:
                    continue
                r = wp.sqrt(r2)
                wk = F(0.0)
                if wp.static(artificial):
                    wk = kern.w(r, p.inv_h, p.kernel_norm)
                gradw = kern.dwdr(r, p.inv_h, p.kernel_norm) / r * xij
                t = pair_tensor(si, ri, w.stress_term, w.art_stress, j, wk, p)
                fij = pr.mass[j] * (t * gradw)
                if frictionless:
                    # the same projection as the momentum pass gives the ice (-ni: the push on the body)
                    nc = contact_normal(ni, w.surface_dir[j], p)
                    q = wp.min(wp.dot(fij, nc), F(0.0))
                    fij = q * nc
                    if wp.static(friction_on):
                        if mu > F(0.0):
                            fij = fij + (q * mu) * w.friction[j]
                acc += fij
        w.body_impulse[i - solid_count] = w.body_impulse[i - solid_count] + (p.dt * mi) * acc
        if wp.static(water):
            w.water_impulse[i] = w.water_impulse[i] + p.water_dt * f_water

    return body_impulse
