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
"""

import functools

import warp as wp

from ..sph.kernel_function import cubic_spline
from ..sph.pair import contact_normal_func, pair_terms
from ..sph.params import sph_params_type
from ..neighbors.access import neighbor_access, neighbor_struct
from ..types import mat_type, vec_type

__all__ = ["body_impulse_kernel"]


@functools.cache
def body_impulse_kernel(dim: int, F, kernel_correction: bool, artificial: bool = True, friction_on: bool = False,
                        search: str = "list"):
    V, M = vec_type(F), mat_type(F)
    P = sph_params_type(F)
    kern = cubic_spline(F)
    _, pair_tensor = pair_terms(F, kernel_correction, artificial)
    contact_normal = contact_normal_func(F)
    NB = neighbor_struct(F)
    nb_home, nb_ref, nb_span, nb_pick = neighbor_access(dim, F, search)

    @wp.kernel(module="unique", enable_backward=False)
    def body_impulse(
        tid_offset: int,
        x: wp.array(dtype=V),
        stress_term: wp.array(dtype=M),
        art_stress: wp.array(dtype=M),
        mass: wp.array(dtype=F),
        normal: wp.array(dtype=V),
        surface_dir: wp.array(dtype=V),
        friction: wp.array(dtype=V),
        body: wp.array(dtype=wp.int32),
        body_friction: wp.array(dtype=F),
        nbr: NB,
        solid_count: int,
        p: P,
        # outputs
        impulse: wp.array(dtype=V),
    ):
        i = wp.tid() + tid_offset
        xi = x[i]
        si = stress_term[i]
        ri = M()
        if wp.static(artificial):
            ri = art_stress[i]
        ni = normal[i]
        frictionless = wp.dot(ni, ni) > F(0.0)
        mu = body_friction[body[i]]
        acc = V()
        nb_ci = nb_home(nbr, i)
        nb_xri = nb_ref(nbr, i)
        for nb_g in range(nbr.groups):
            nb_span_g = nb_span(nbr, i, nb_ci, nb_g)
            for k in range(nb_span_g[0], nb_span_g[1]):
                j = nb_pick(nbr, i, nb_xri, nb_ci, nb_g, k)
                if j < 0:
                    continue
                if j >= solid_count:
                    continue
                xij = xi - x[j]
                r2 = wp.dot(xij, xij)
                if r2 >= p.support_sq:
                    continue
                r = wp.sqrt(r2)
                w = F(0.0)
                if wp.static(artificial):
                    w = kern.w(r, p.inv_h, p.kernel_norm)
                gradw = kern.dwdr(r, p.inv_h, p.kernel_norm) / r * xij
                t = pair_tensor(si, ri, stress_term, art_stress, j, w, p)
                fij = mass[j] * (t * gradw)
                if frictionless:
                    # the same projection as the momentum pass gives the ice (-ni: the push on the body)
                    nc = contact_normal(ni, surface_dir[j], p)
                    q = wp.min(wp.dot(fij, nc), F(0.0))
                    fij = q * nc
                    if wp.static(friction_on):
                        if mu > F(0.0):
                            fij = fij + (q * mu) * friction[j]
                acc += fij
        impulse[i - solid_count] = impulse[i - solid_count] + (p.dt * mass[i]) * acc

    return body_impulse
