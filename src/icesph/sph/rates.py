r"""First pair pass of a step: velocity gradient, continuity, XSPH and the position update.

For a solid particle :math:`i`, with half-step velocities :math:`v^{n+1/2} = v^n + \tfrac{\Delta t}{2} a^n`
(formed on the fly for every neighbour), the mid-step separation
:math:`x_{ij} = x^n_i - x^n_j + \tfrac{\Delta t}{2}(v_i - v_j)^{n+1/2}` (which centres the rates in time: the
step is second order in the strain too) and :math:`V_j = m_j/\rho_j`:

* Velocity gradient :math:`L_i = \nabla v` (:math:`L_{ab} = \partial v_a/\partial x_b`), either

  - SFDI (paper Eq. 8; Ma 2008), written for 2D and 3D alike as the least-squares fit of a linear
    velocity field: :math:`L_i = A_i N_i^{-1}` with
    :math:`A_i = \sum_j (v_j - v_i) \otimes x_{ji} W_{ij} / r_{ij}^2` and
    :math:`N_i = \sum_j x_{ji} \otimes x_{ji} W_{ij} / r_{ij}^2`. In 2D, Eq. 8 is exactly this with the
    2x2 inverse written out; the zz entry of N is set to a positive value (the z column of A is zero). SFDI is exact for
    linear velocity fields, also at free surfaces.
  - plain SPH: :math:`L_i = \sum_j V_j (v_j - v_i) \otimes \nabla_i W_{ij}`.

* Continuity (paper Eq. 5): :math:`\dot\rho_i = \rho_i \sum_j V_j (v_i - v_j)\cdot\nabla_i W_{ij}`.
  (Eq. 5 as printed carries :math:`m_i` in front; :math:`\rho_i` is what makes it dimensionally right.)
* XSPH (paper Eq. 7): :math:`\dot x_i = v_i + \bar\varepsilon \sum_{j \in \text{solid}} V_j (v_j - v_i) W_{ij}`.

Body particles take part with their body's velocity; they are skipped by XSPH (free slip). For a body
with frictionless, unilateral contact (the default) the body velocity seen from ice particle i is
:math:`v_i - ((v_i - v_b)\cdot n)\,n` (n the outward normal at the body particle) where the pair pushes in
the momentum pass, so sliding along the body strains nothing (with the body's own velocity the wall shears
the ice as if it stuck), and :math:`v_i` where the pair would pull, since the momentum pass drops that
force: the strain a pair makes is then always conjugate to the force it carries, so contact neither
creates nor destroys energy. (Without that, the quasi-static three-point bend gained 30% more strain
energy than the load did work.) The push test uses the stresses of the start of the step, which the
momentum pass of the previous step used. They are
moved with their body's prescribed velocity. Clamp particles (indices ``[solid_count, strained_count)``)
also get a velocity gradient: they are solid material held at the body's motion, and their stress comes
from their own deformation (see :mod:`icesph.boundaries`).

For the hourglass control (:mod:`icesph.sph.momentum`) it also takes the least shear stiffness among a
particle and its neighbours, and zero next to a body's dummy particles: the control is off within a
support of a crack, so it neither holds a crack shut nor pulls across it, and off where a body touches,
since there the velocity gradient leaves out the sliding along the body, which the control would then resist.

A first-order kernel-gradient correction matrix
:math:`B_i = \left(\sum_j V_j x_{ji} \otimes \nabla_i W_{ij}\right)^{-1}` is formed here too (the
momentum pass may use it; it is the identity for a full, regular neighbourhood). It has no array of its
own: the solver passes the pair-force terms S as ``correction``, and the constitutive pass turns each
:math:`B_i` into :math:`S_i = \sigma_i B_i / \rho_i^2`. That is safe within this pass, which reads
:math:`S_j` of the dummy particles only (for the push test), and :math:`S_i` of particle i itself before it
writes :math:`B_i` there; it saves 36 bytes per particle in float32.
"""

import functools

import warp as wp

from ..neighbors.access import neighbor_access, neighbor_struct
from ..types import mat_type, vec_type
from .kernel_function import cubic_spline
from .pair import contact_normal_func, pair_terms
from .params import sph_params_type

__all__ = ["rates_kernel", "midstep_kernel", "GRADIENTS"]

GRADIENTS = ("sfdi", "sph")


@functools.cache
def midstep_kernel(F):
    r"""Every particle's mid-step position :math:`x^n + \tfrac{\Delta t}{2} v^{n+1/2}` (a body particle's with its
    body's velocity): the rates pass and the hourglass control take the pair separations from it."""
    V = vec_type(F)
    P = sph_params_type(F)

    @wp.kernel(module="unique", enable_backward=False)
    def midstep(
        tid_offset: int,
        x: wp.array(dtype=V),
        v: wp.array(dtype=V),
        a: wp.array(dtype=V),
        body: wp.array(dtype=wp.int32),
        body_velocity: wp.array(dtype=V),
        solid_count: int,
        p: P,
        x_mid: wp.array(dtype=V),
    ):
        i = wp.tid() + tid_offset
        half_dt = F(0.5) * p.dt
        vi = V()
        if i < solid_count:
            vi = v[i] + half_dt * a[i]
        else:
            vi = body_velocity[body[i]]
        x_mid[i] = x[i] + half_dt * vi

    return midstep


@functools.cache
def rates_kernel(dim: int, F, gradient: str, kernel_correction: bool, artificial: bool = True, search: str = "list"):
    if gradient not in GRADIENTS:
        raise ValueError(f"velocity gradient must be one of {GRADIENTS}, got {gradient!r}")
    V, M = vec_type(F), mat_type(F)
    P = sph_params_type(F)
    kern = cubic_spline(F)
    _, pair_tensor = pair_terms(F, kernel_correction, artificial)
    contact_normal = contact_normal_func(F)
    use_sfdi = gradient == "sfdi"
    NB = neighbor_struct(F)
    nb_home, nb_ref, nb_span, nb_pick = neighbor_access(dim, F, search)

    @wp.kernel(module="unique", enable_backward=False)
    def rates(
        tid_offset: int,
        x: wp.array(dtype=V),
        x_mid: wp.array(dtype=V),
        v: wp.array(dtype=V),
        a: wp.array(dtype=V),
        rho: wp.array(dtype=F),
        mass: wp.array(dtype=F),
        body: wp.array(dtype=wp.int32),
        body_velocity: wp.array(dtype=V),
        normal: wp.array(dtype=V),
        stress_term: wp.array(dtype=M),
        art_stress: wp.array(dtype=M),
        stiffness: wp.array(dtype=F),
        nbr: NB,
        solid_count: int,
        strained_count: int,
        p: P,
        # outputs
        x_out: wp.array(dtype=V),
        v_out: wp.array(dtype=V),
        rho_out: wp.array(dtype=F),
        grad_v: wp.array(dtype=M),
        correction: wp.array(dtype=M),
        stiffness_near: wp.array(dtype=F),
        surface_dir: wp.array(dtype=V),
    ):
        i = wp.tid() + tid_offset
        half_dt = F(0.5) * p.dt
        vi = V()
        if i >= solid_count:
            vb = body_velocity[body[i]]
            x_out[i] = x[i] + p.dt * vb
            v_out[i] = vb
            if i >= strained_count:
                # dummies: their stress enters uncorrected (icesph.boundaries.dummy), and they have no velocity
                # gradient (zero, as allocated; the store also keeps ptxas at 80 registers instead of 96)
                grad_v[i] = M()
                return
            vi = vb
        else:
            vi = v[i] + half_dt * a[i]
        xi = x[i]
        xmi = x_mid[i]
        rhoi = rho[i]
        drho = F(0.0)
        xsph = V()
        lhs = M()
        nmat = M()
        bmat = M()
        fullness = V()
        hg_on = p.hourglass > F(0.0) and i < strained_count
        g_near = F(0.0)
        if hg_on:
            g_near = stiffness[i]
        nb_ci = nb_home(nbr, i)
        nb_xri = nb_ref(nbr, i)
        for nb_g in range(nbr.groups):
            nb_span_g = nb_span(nbr, i, nb_ci, nb_g)
            for k in range(nb_span_g[0], nb_span_g[1]):
                j = nb_pick(nbr, i, nb_xri, nb_ci, nb_g, k)
                if j < 0:
                    continue
                # the pair's separation half-way through the step, x + dt/2 v^{n+1/2}: the velocity gradient and
                # the density rate are then centred in time, as the half-step velocities are (second order)
                xij = xmi - x_mid[j]
                r2 = wp.dot(xij, xij)
                if r2 >= p.support_sq:
                    continue
                r = wp.sqrt(r2)
                w, dwdr = kern.w_dwdr(r, p.inv_h, p.kernel_norm)
                gradw = dwdr / r * xij
                if hg_on:
                    if j < strained_count:
                        g_near = wp.min(g_near, stiffness[j])
                    else:
                        g_near = F(0.0)  # next to a body, whose contact the velocity gradient does not see as strain
                vj = V()
                is_solid = j < solid_count
                if is_solid:
                    vj = v[j] + half_dt * a[j]
                else:
                    vj = body_velocity[body[j]]
                    nj = normal[j]
                    if i < solid_count:
                        nj = contact_normal(nj, surface_dir[i], p)
                    if i < solid_count and wp.dot(nj, nj) > F(0.0):
                        # frictionless, unilateral body: where the pair pushes (the same test as the momentum
                        # pass, on the stresses it last used), the body moves the ice along its normal only,
                        # so sliding is no strain; where it would pull, the pair carries no force, so it
                        # strains nothing either (work and strain energy stay conjugate)
                        t = pair_tensor(stress_term[i], art_stress[i], stress_term, art_stress, j, w, p)
                        push = wp.dot(t * gradw, nj) >= F(0.0)
                        if push:
                            vj = vi - wp.dot(vi - vj, nj) * nj
                        else:
                            vj = vi
                vol = mass[j] / rho[j]
                vji = vj - vi
                drho += vol * wp.dot(-vji, gradw)
                if wp.static(kernel_correction):
                    bmat += vol * wp.outer(-xij, gradw)
                if is_solid:
                    xsph += vol * w * vji
                    fullness += vol * gradw
                if wp.static(use_sfdi):
                    b = -xij * (w / (r * r))
                    lhs += wp.outer(vji, b)
                    nmat += wp.outer(-xij, b)
                else:
                    lhs += vol * wp.outer(vji, gradw)
        g = lhs
        if wp.static(use_sfdi):
            if wp.static(dim == 2):
                # no z neighbours in plane strain: any positive zz entry leaves the xy block's inverse as is
                nmat[2, 2] = F(0.5) * (nmat[0, 0] + nmat[1, 1])
            scale = wp.trace(nmat) / F(3.0)
            # a particle whose neighbours do not span the space (e.g. all on a line) gets no gradient
            if wp.determinant(nmat) > F(1.0e-6) * scale * scale * scale:
                g = lhs * wp.inverse(nmat)
            else:
                g = M()
        if wp.static(kernel_correction):
            if wp.static(dim == 2):
                bmat[2, 2] = F(1.0)
            cinv = wp.identity(n=3, dtype=F)
            if wp.determinant(bmat) > F(0.01):
                cinv = wp.inverse(bmat)
            correction[i] = wp.transpose(cinv)
            if wp.static(not use_sfdi):
                g = g * cinv
        grad_v[i] = g
        if hg_on:
            stiffness_near[i] = g_near
        if i < solid_count:
            # the direction into the ice at a free surface (the gradient of sum_j V_j W_ij points to where the
            # ice is); zero inside, where that gradient nearly vanishes
            sd = V()
            fl = wp.length(fullness)
            if fl * p.h > F(0.2):
                sd = fullness / fl
            surface_dir[i] = sd
            rho_out[i] = rhoi + p.dt * rhoi * drho
            x_out[i] = xi + p.dt * (vi + p.xsph_eps * xsph)

    return rates

