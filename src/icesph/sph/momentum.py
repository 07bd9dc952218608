r"""Second pair pass: the momentum equation (paper Eq. 6) and the closing half kick.

.. math::

    a_i = \sum_j m_j\left(\frac{\sigma_i}{\rho_i^2} + \frac{\sigma_j}{\rho_j^2} - \Pi_{ij} I
          + f_{ij}^n (R_i + R_j)\right)\nabla_i W_{ij} + g + b_i(t)

with tension-positive stress, the buoyancy and drag of :mod:`icesph.water` included in :math:`g`, :math:`f_{ij} = W_{ij}/W(\Delta d, h)`, the artificial stress :math:`R` of
:mod:`icesph.sph.artificial_stress`, the body load :math:`b_i` of the case and Monaghan's viscosity

.. math::

    \Pi_{ij} = \frac{-\alpha \bar c \mu_{ij} + \beta\mu_{ij}^2}{\bar\rho_{ij}}, \quad
    \mu_{ij} = \frac{h\, v_{ij}\cdot x_{ij}}{r_{ij}^2 + 0.01 h^2} \text{ if } v_{ij}\cdot x_{ij} < 0 \text{ else } 0,

Optionally (``kernel_correction``) the stress terms carry the correction matrices of
:mod:`icesph.sph.rates`, :math:`\sigma_i B_i/\rho_i^2 + \sigma_j B_j/\rho_j^2`, which keeps the pair force
antisymmetric (momentum is conserved) and restores the gradient's first-order consistency near free
surfaces. A pair with a particle of a body with unilateral contact keeps only the part of its force
along the body's outward normal, and only where it pushes (:class:`icesph.state.Body`).

Coulomb friction (bodies with ``contact = "coulomb"``, coefficient :math:`\mu_b`). Ice particle i touches
bodies through pairs that push with :math:`f_{n,ij} \ge 0` (accelerations) along :math:`n_j`. Its sliding
velocity is taken where the step would leave it without friction, at the next half step,
:math:`u = v_i^{n+1/2} + \Delta t\, a_i^{\text{other}} - \bar v_b` (:math:`\bar v_b` and the mean normal
:math:`\bar n` weighted by :math:`f_n`), and :math:`u_t = u - (u\cdot\bar n)\bar n`. Each pushing pair then
adds :math:`-\mu_b f_{n,ij}\, s_i\, \hat u_t` with one share :math:`s_i = \min(1, |u_t| / (\Delta t \sum_j
\mu_b f_{n,ij}))` per particle: the full kinetic friction where the particle slides through the step, just
what stops the sliding where less would do (sticking, the static friction). It needs no pair history and
no regularising speed, and it never reverses the sliding, so it only takes energy out. The particle's
:math:`-s_i\hat u_t` is written to ``friction`` so that :mod:`icesph.bodies.forces` gives each body particle the
exact reaction of each pair. The viscosity is applied between solid particles only (free slip at walls and bodies, paper Sec. 3.3). Velocities in the
viscosity are the half-step ones. With water particles, each water neighbour j adds the pair force of
:func:`icesph.sph.fluid.water_pair_func` (the water's pressure and the pressure the ice particle shows the
water in that pair, Adami et al. 2012; no viscosity: the water slips along the ice), the exact opposite of what the water's momentum pass
gives j, so ice and water exchange momentum equally and oppositely; it is also added to the particle's
water impulse (the water's load on the ice). The kernel then closes the velocity-Verlet step,
:math:`v^{n+1} = v^n + \tfrac{\Delta t}{2}(a^n + a^{n+1})`, and flags a non-finite or runaway velocity.
"""

import functools

import warp as wp

from ..boundaries.wall_pressure import wall_pressure_func
from ..neighbors.access import neighbor_access, neighbor_struct
from ..state import bodies_struct, fields_struct, particles_struct
from ..types import mat_type, vec_type
from ..water.buoyancy import water_forces
from .fluid import ghost_column_func, water_pair_func
from .kernel_function import cubic_spline
from .loads import load_travel_func
from .pair import contact_normal_func, pair_terms
from .params import Features, sph_params_type
from .work import work_struct

__all__ = ["momentum_kernel"]


@functools.cache
def momentum_kernel(f: Features):
    dim, F = f.dim, f.F
    V, M = vec_type(F), mat_type(F)
    P = sph_params_type(F)
    PR, BD, FL, WK = particles_struct(F), bodies_struct(F), fields_struct(F), work_struct(F)
    kern = cubic_spline(F)
    _, pair_tensor = pair_terms(F, f.kernel_correction, f.artificial)
    contact_normal = contact_normal_func(F)
    water_acceleration = water_forces(F)
    water_pair = water_pair_func(F, f.water_kernel, True)
    ghost_force = ghost_column_func(F, f.water_kernel).force
    ghosts = f.water_ghosts
    wall_pressure = wall_pressure_func(F)
    artificial, hourglass, friction_on = f.artificial, f.hourglass, f.friction
    buoyancy, water, loads, substep = f.buoyancy, f.water, f.loads, f.substep
    load_travel = load_travel_func(F)
    NB = neighbor_struct(F)
    nb_home, nb_ref, nb_span, nb_pick = neighbor_access(dim, F, f.search, f.multires)

    @wp.kernel(module="unique", enable_backward=False)
    def momentum(
        tid_offset: int,
        pr: PR,
        bd: BD,
        s: FL,
        nbr: NB,
        kick: F,
        speed_limit: F,
        p: P,
        # outputs (s: the state of the step's start, for v^n and a^n; out: the new one, whose positions,
        # densities and stresses the force is taken at)
        out: FL,
        w: WK,
    ):
        i = wp.tid() + tid_offset
        solid_count = pr.solid_count
        strained_count = pr.strained_count
        half_dt = F(0.5) * p.dt
        xi = out.x[i]
        vi = s.v[i] + half_dt * s.a[i]
        rhoi = out.rho[i]
        si = w.stress_term[i]
        ri = M()
        if wp.static(artificial):
            ri = w.art_stress[i]
        acc = V()
        hg_rate = V()
        li = M()
        gi = F(0.0)
        x0i = V()
        xmi = V()
        if wp.static(hourglass):
            li = w.grad_v[i]
            gi = w.shear_stiffness_near[i]
            x0i = pr.x0[i]
            xmi = w.x_mid[i]
        covered = int(0)  # an ice particle sits right above this one (its top face is not the sheet's top)
        # Coulomb friction: sum over pushing pairs of mu f_n, and of f_n times the body's normal and velocity
        mu_push = F(0.0)
        push_sum = F(0.0)
        push_n = V()
        push_v = V()
        mi = pr.mass[i]
        # water neighbours: the interface's pressure force, with this particle's pressure in each pair taken from
        # the water particle's (icesph.boundaries.wall_pressure); its sum is the water's load on the particle
        f_water = V()
        nb_ci = nb_home(nbr, i)
        nb_xri = nb_ref(nbr, i)
        for nb_g in range(nbr.groups):
            nb_span_g = nb_span(nbr, i, nb_ci, nb_g)
            for k in range(nb_span_g[0], nb_span_g[1]):
                j = nb_pick(nbr, i, nb_xri, nb_ci, nb_g, k)
                if j < 0:
                    continue
                xij = xi - out.x[j]
                if wp.static(water):
                    if j >= pr.body_end:
                        if wp.static(substep):
                            if p.water_pairs == 0:
                                continue  # an ice step between the water's: the water's load is held
                        # ice-water: the interface traction, the water's pair term with this particle as its wall
                        rhoj = out.rho[j]
                        pj = w.pressure[j - pr.body_end]
                        f_water += water_pair.pressure_force(xij, mi / rhoi, pr.mass[j] / rhoj,
                                                             wall_pressure(pj, rhoj, p.gravity, xij), pj, p,
                                                             p.w_ice_core_radius)
                        if wp.static(ghosts):
                            # the reaction of the ghosts above this particle's face on the water particle
                            f_water -= ghost_force(out.x[j], xi, -w.surface_dir[i], mi / rhoi, pr.mass[j] / rhoj,
                                                   pj, rhoj, p.gravity, w.ghost_cover[j - pr.body_end], p)
                        continue
                r2 = wp.dot(xij, xij)
                if r2 >= p.support_sq:
                    continue
                r = wp.sqrt(r2)
                wk = F(0.0)
                dwdr_r = F(0.0)
                if wp.static(artificial):
                    wk, dwdr = kern.w_dwdr(r, p.inv_h, p.kernel_norm)
                    dwdr_r = dwdr / r
                else:
                    dwdr_r = kern.dwdr(r, p.inv_h, p.kernel_norm) / r
                gradw = dwdr_r * xij
                rhoj = out.rho[j]
                t = pair_tensor(si, ri, w.stress_term, w.art_stress, j, wk, p)
                fij = pr.mass[j] * (t * gradw)
                if j >= solid_count:
                    nj = contact_normal(pr.normal[j], w.surface_dir[i], p)
                    if wp.dot(nj, nj) > F(0.0):
                        # unilateral contact with a body: keep the push along its normal
                        fn = wp.max(wp.dot(fij, nj), F(0.0))
                        fij = fn * nj
                        if wp.static(friction_on):
                            b = pr.body[j]
                            mu_b = bd.friction[b]
                            if mu_b > F(0.0) and fn > F(0.0):
                                mu_push += mu_b * fn
                                push_sum += fn
                                push_n += fn * nj
                                push_v += fn * bd.velocity[b]
                acc += fij
                if j < strained_count:
                    vij = vi - (s.v[j] + half_dt * s.a[j])
                    if wp.static(hourglass):
                        if gi > F(0.0):
                            x0ij = x0i - pr.x0[j]
                            if wp.dot(x0ij, x0ij) < p.support_sq:
                                # the part of the pair's relative velocity that the two velocity gradients do
                                # not predict (zero for any quadratic velocity field): a zig-zag (hourglass)
                                # mode; on the separation the gradients were taken at (half-way through the
                                # step, see the rates pass), so that it is exactly zero for a linear field
                                e = vij - (F(0.5) * (li + w.grad_v[j])) * (xmi - w.x_mid[j])
                                # a pair counts as much as its weaker particle is intact: a crack is no hourglass
                                share = wp.min(gi, w.shear_stiffness_near[j]) / gi
                                hg_rate += (share * pr.mass[j] / rhoj * dwdr_r) * e
                    if j < solid_count:
                        if wp.static(buoyancy):
                            dz = -wp.dot(xij, p.up)
                            if dz > F(0.5) * p.cell and dz < F(1.5) * p.cell:
                                if wp.length(-xij - dz * p.up) < F(0.5) * p.cell:
                                    covered = 1
                        vr = wp.dot(vij, xij)
                        if vr < F(0.0):
                            mu = p.h * vr / (r * r + F(0.01) * p.h * p.h)
                            pi_ij = (-p.visc_alpha * p.sound_speed * mu + p.visc_beta * mu * mu) / (F(0.5) * (rhoi + rhoj))
                            acc -= (pr.mass[j] * pi_ij) * gradw
        if wp.static(hourglass):
            # accumulate lap(u) of the unpredicted displacement, turning with the particle's spin; the
            # acceleration is 2 zeta G_i / rho_i times it, G_i the shear stiffness particle i has now
            # (kick = 0 is the priming force evaluation, which must not advance it)
            h_new = w.hourglass[i]
            if kick > F(0.0):
                spin = F(0.5) * (li - wp.transpose(li))
                h_new = h_new + p.dt * (hg_rate + spin * h_new)
                w.hourglass[i] = h_new
            acc += (F(2.0) * p.hourglass * gi / rhoi) * h_new
        acc += p.gravity
        if wp.static(buoyancy):
            acc += water_acceleration(xi, vi, rhoi, p.water_on, p.water_level, p.water_density, p.up, p.g_mag,
                                      p.cell, p.drag_linear, p.drag_quadratic, p.current)
            if covered == 0 and w.dry_top[i] != 0:
                # the dry top face of a sheet pushed below the level: the water presses on its bottom only
                sub = p.water_level - wp.dot(xi, p.up) - F(0.5) * p.cell
                if sub > F(0.0):
                    acc += (p.water_density * p.g_mag * sub * p.dry_area / mi) * p.up
        if wp.static(water):
            if wp.static(substep):
                if p.water_pairs == 0:
                    f_water = w.water_force[i]
                else:
                    w.water_force[i] = f_water
            acc += f_water / mi
            if kick > F(0.0):
                w.water_impulse[i] = w.water_impulse[i] + p.dt * f_water
        if wp.static(loads):
            step = s.step[0] + 1
            t_new = F(step) * p.dt
            if t_new >= p.load_t_start and t_new <= p.load_t_end:
                scale = F(1.0)
                if p.load_ramp > F(0.0):
                    scale = wp.min(F(1.0), (t_new - p.load_t_start) / p.load_ramp)
                if p.load_half_width > F(0.0):
                    # a moving strip: the part of this particle's cell (about its reference x) that it covers
                    centre = p.load_x0 + p.load_speed * load_travel(t_new - p.load_move_start, p.load_accel_time)
                    half_cell = F(0.5) * p.cell
                    x_ref = pr.x0[i][0]
                    cover = wp.min(x_ref + half_cell, centre + p.load_half_width) - wp.max(
                        x_ref - half_cell, centre - p.load_half_width)
                    scale = scale * wp.max(cover, F(0.0)) / p.cell
                acc += scale * pr.load[i]
        if wp.static(friction_on):
            fric = V()
            if mu_push > F(0.0):
                nbar = wp.normalize(push_n)
                u = vi + p.dt * acc - push_v / push_sum
                ut = u - wp.dot(u, nbar) * nbar
                slide = wp.length(ut)
                if slide > F(0.0):
                    share = F(1.0)
                    if slide < p.dt * mu_push:
                        share = slide / (p.dt * mu_push)
                    fric = (-share / slide) * ut
                    acc += mu_push * fric
            w.friction[i] = fric
        vn = s.v[i] + kick * (s.a[i] + acc)
        out.a[i] = acc
        out.v[i] = vn
        speed = wp.length(vn)
        if not (speed <= speed_limit):
            w.unstable[0] = i + 1

    return momentum
