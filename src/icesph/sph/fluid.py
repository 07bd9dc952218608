r"""Water as a phase: weakly compressible SPH (WCSPH) for the water particles, and its pair term.

The water is weakly compressible: its pressure follows from its density by the linear equation of state
:math:`p = c_0^2(\rho - \rho_0)` (:class:`icesph.materials.WeaklyCompressibleFluid`), with a sound speed
:math:`c_0` at least ten times the flow's (checked before a run: :mod:`icesph.water.tank`). With
:math:`V_j = m_j/\rho_j`, :math:`\nabla_i W_{ij}` at the water's smoothing length (the larger of the two
phases' where a pair mixes two spacings, so the pair term is the same seen from either side):

* continuity (the volume form of paper Eq. 5) with density diffusion (delta-SPH in the form of Fourtakas
  et al. 2019, DualSPHysics' default), on the mid-step separations and half-step velocities as the ice's:

  .. math:: \dot\rho_i = \rho_i \sum_j V_j\, v_{ij}\cdot\nabla_i W_{ij}
            + 2\delta h c_0 \sum_{j \in \text{water}} V_j\, \tilde\rho_{ji}\, \frac{x_{ji}\cdot\nabla_i W_{ij}}{r_{ij}^2},
            \qquad \tilde\rho_{ji} = \rho_j - \rho_i - \frac{\rho_0\, g\cdot x_{ji}}{c_0^2},

  where :math:`\tilde\rho_{ji}` is the difference of the densities' dynamic parts: the hydrostatic one,
  :math:`\rho_0 g\cdot x/c_0^2`, is left out, so the diffusion does not pull a water column at rest away
  from its hydrostatic state (what the plain Molteni & Colagrossi term does). Every neighbour counts in
  the velocity divergence, the walls' and the ice's with their own velocities (the ice's at the half
  step, a body's its body's) and volumes; only water pairs diffuse. Where the ice or a wall cuts a water
  particle's kernel off, the sum of the Fourtakas term over the water alone no longer vanishes for a
  density that varies linearly (a wave's, under a sheet), and it then moves mass across the interface's
  layer of water. ``water.diffusion_form = "renormalised"`` takes Antuono et al. (2010)'s form instead,

  .. math:: \tilde\rho_{ji} = \rho_j - \rho_i - \tfrac12\,(\langle\nabla\rho\rangle_i
            + \langle\nabla\rho\rangle_j)\cdot x_{ji}, \qquad
            \langle\nabla\rho\rangle_i = A_i^{-1} \sum_{j \in \text{water}} V_j (\rho_j - \rho_i)\nabla_i W_{ij},
            \quad A_i = \sum_{j \in \text{water}} V_j\, \nabla_i W_{ij} \otimes x_{ji},

  the renormalised gradient over the water alone (:func:`fluid_density_gradient_kernel`, a pass before the
  rates): exact for any density linear in space, the hydrostatic one included, however the kernel is cut
  off, so the term vanishes there (a particle whose water neighbours do not span the space, det A below
  0.01, as the ice's kernel correction, takes the uncorrected sum);
* momentum, for every pair with a water particle in it (:func:`water_pair_func`):

  .. math:: m_i \dot v_i \mathrel{+}= -\left(V_i V_j (P_i + P_j) + m_i m_j \Pi_{ij}\right)\nabla_i W_{ij},
            \qquad \Pi_{ij} = -\frac{\alpha c_0 \mu_{ij}}{\bar\rho_{ij}},

  with Monaghan's viscosity (:math:`\mu_{ij} = h\, v_{ij}\cdot x_{ij}/(r_{ij}^2 + 0.01 h^2)` where the pair
  approaches, else 0) between water particles only (the water slips along the ice and the walls, as the ice
  does along bodies), gravity and, in the damping zones at the tank's ends, a relaxation of the velocity
  :math:`-\beta_{max} q^2 v` (q: how far into the zone, 0 to 1) that keeps waves from coming back, and
  while a static case settles, :math:`-\lambda v` everywhere (``water.settling_rate``).
  :math:`P` is a water particle's pressure, and a solid particle's (ice, clamp or body) the pressure it
  shows the water in that pair (:mod:`icesph.boundaries.wall_pressure`: Adami, Hu & Adams 2012). The pair force is
  antisymmetric in i and j, so the water and whatever it touches exchange momentum equally and oppositely:
  the ice's and the bodies' passes add the same term from their side.

A water-ice pair (the clamps, the ice held fixed, included) also carries a core repulsion, :math:`K (1 - r/r_0)^2` along the pair for :math:`r < r_0`,
with :math:`r_0` 0.6 of the mean of the two spacings (a pair's distance at the start is that mean) and
:math:`K = 0.1 \rho_w c_0^2\, dx_s^{d-1}` (:func:`interface_core`), and where the water is coarser than the
ice (``water.spacing_ratio = 2``) a pair of water and a body particle too. A sheet thinner than the coarse water's kernel
reaches is no full wall: the kernel overhangs its top, the water's pressure then pushes the water particles
next to it into it, and the pressure pair force, whose gradient vanishes at r = 0, holds nothing back at the
ice's scale (without the core two water particles ended inside the flexural-wave tank's sheet). At equal
spacings the same happens where water floods the top of a floe: there its pressure is next to nothing, so
the pressure pair term holds nothing back either, and in the sloping structure's 14 s on water 14 water
particles ended between the top particles of the sheet, 0.2 to 0.5 of a spacing from them. Walls and hulls
at the ice's spacing keep the generalised wall condition alone, which holds the water off them (no water
particle passes a wall in the dam break). The core acts only on a water particle that has come within 0.6 of
its start distance, so water at rest beside the ice does not feel it (the quick variants of the shipped water
cases, the slope's aside, give the figures they gave without it, bit for bit, over their first 800 steps), and
as a pair force it keeps momentum balanced.

The step is the ice's velocity Verlet (:mod:`icesph.integration.solver`): :func:`fluid_rates_kernel` moves the
water and advances its density, and the pressure with it; :func:`fluid_momentum_kernel` closes the step.
"""

import functools

import warp as wp

from ..boundaries.wall_pressure import wall_pressure_func
from ..neighbors.access import neighbor_access, neighbor_struct
from ..state import bodies_struct, fields_struct, particles_struct
from ..types import DeviceFunctions, mat_type, vec_type
from .kernel_function import cubic_spline, wendland_c2
from .params import Features, sph_params_type
from .work import work_struct

__all__ = ["water_kernel", "water_pair_func", "interface_core", "fluid_density_gradient_kernel", "fluid_rates_kernel",
           "fluid_momentum_kernel"]


def water_kernel(F, name: str):
    """The device kernel of the water's pairs by its name (:data:`icesph.sph.kernel_function.KERNELS`)."""
    return wendland_c2(F) if name == "wendland-c2" else cubic_spline(F)


@functools.cache
def water_pair_func(F, kernel: str = "cubic-spline", core: bool = False):
    """Device functions of a pair with a water particle in it, at the water's kernel (``p.w_*``):

    ``parts(xij, vij, rho_i, rho_j, m_i, m_j, p) -> (W_ij, grad_i W_ij, f_visc)``: the kernel, its gradient
    and the viscous pair force on i, all zero beyond the support; ``force(xij, vij, vol_i, vol_j, P_i, P_j,
    rho_i, rho_j, m_i, m_j, p)``: the whole pair force on i [N] (per metre in 2D) of two water particles;
    ``pressure_force(xij, vol_i, vol_j, P_i, P_j, p, core_radius)``: its pressure part, all of a water-solid
    pair's (the water slips along the ice and the walls, as the ice does along bodies), with, where ``core``,
    the interface's core repulsion within ``core_radius`` (``p.w_ice_core_radius`` for a water-ice pair,
    ``p.w_core_radius`` for a water-body pair: :func:`interface_core`)."""
    V = vec_type(F)
    P = sph_params_type(F)
    kern = water_kernel(F, kernel)

    @wp.func
    def parts(xij: V, vij: V, rho_i: F, rho_j: F, m_i: F, m_j: F, p: P):
        r2 = wp.dot(xij, xij)
        if r2 >= p.w_support_sq or r2 == F(0.0):
            return F(0.0), V(), V()
        r = wp.sqrt(r2)
        wk, dwdr = kern.w_dwdr(r, p.w_inv_h, p.w_kernel_norm)
        gradw = (dwdr / r) * xij
        f_visc = V()
        vr = wp.dot(vij, xij)
        if vr < F(0.0):
            mu = p.w_h * vr / (r2 + F(0.01) * p.w_h * p.w_h)
            pi_ij = -p.w_alpha * p.w_c0 * mu / (F(0.5) * (rho_i + rho_j))
            f_visc = -(m_i * m_j * pi_ij) * gradw
        return wk, gradw, f_visc

    @wp.func
    def force(xij: V, vij: V, vol_i: F, vol_j: F, p_i: F, p_j: F, rho_i: F, rho_j: F, m_i: F, m_j: F, p: P) -> V:
        wk, gradw, f_visc = parts(xij, vij, rho_i, rho_j, m_i, m_j, p)
        return -(vol_i * vol_j * (p_i + p_j)) * gradw + f_visc

    @wp.func
    def pressure_force(xij: V, vol_i: F, vol_j: F, p_i: F, p_j: F, p: P, core_radius: F) -> V:
        """The pressure part alone: a water particle and a solid one (free slip: no viscosity across it)."""
        r2 = wp.dot(xij, xij)
        if r2 >= p.w_support_sq or r2 == F(0.0):
            return V()
        r = wp.sqrt(r2)
        scale = -(vol_i * vol_j * (p_i + p_j) * kern.dwdr(r, p.w_inv_h, p.w_kernel_norm) / r)
        if wp.static(core):
            if r < core_radius:
                q = F(1.0) - r / core_radius
                scale += p.w_core_force * q * q / r
        return scale * xij

    return DeviceFunctions(parts=parts, force=force, pressure_force=pressure_force)


#: the interface's core radius over the mean of the two phases' spacings, and its force at contact over
#: rho_w c0^2 dx_s^(dim-1) (module text; :func:`interface_core`)
CORE_RADIUS = 0.6
CORE_FORCE = 0.1


def interface_core(model) -> tuple[float, float, float]:
    """The water-solid core repulsion of a model with water: (radius of a pair of water and ice or a clamp
    [m], radius of a pair of water and a body particle [m], force at contact [N, per metre in 2D]). The ice and
    its clamps have it at any spacing ratio; a body (a wall, a hull, a structure: the generalised wall
    condition holds the water off them) only where the water is coarser than the ice; radius 0: none."""
    ph = model.water
    if ph is None:
        return 0.0, 0.0, 0.0
    radius = CORE_RADIUS * 0.5 * (ph.spacing + model.spacing)
    force = CORE_FORCE * ph.material.density * ph.material.sound_speed ** 2 * model.spacing ** (model.dim - 1)
    coarse = ph.spacing > model.spacing * (1.0 + 1e-9)
    return radius, (radius if coarse else 0.0), force


#: below this determinant of A_i (1 where the kernel is whole) the renormalised gradient falls back to the sum
RENORMALISE_MIN_DET = 0.01


@functools.cache
def fluid_density_gradient_kernel(f: Features):
    """The renormalised gradient of the water's density (module text), over the water particles, on the
    mid-step positions and the step's densities that :func:`fluid_rates_kernel` then reads:
    ``w.density_gradient``."""
    F = f.F
    V = vec_type(F)
    M = mat_type(F)
    P = sph_params_type(F)
    PR, FL, WK = particles_struct(F), fields_struct(F), work_struct(F)
    kern = water_kernel(F, f.water_kernel)
    NB = neighbor_struct(F)
    nb_home, nb_ref, nb_span, nb_pick = neighbor_access(f.dim, F, f.search, f.multires)
    dim = f.dim

    @wp.kernel(module="unique", enable_backward=False)
    def fluid_density_gradient(
        tid_offset: int,
        pr: PR,
        s: FL,
        nbr: NB,
        p: P,
        # outputs
        w: WK,
    ):
        i = wp.tid() + tid_offset
        xmi = w.x_mid[i]
        rhoi = s.rho[i]
        amat = M()
        total = V()
        nb_ci = nb_home(nbr, i)
        nb_xri = nb_ref(nbr, i)
        for nb_g in range(nbr.groups):
            nb_span_g = nb_span(nbr, i, nb_ci, nb_g)
            for k in range(nb_span_g[0], nb_span_g[1]):
                j = nb_pick(nbr, i, nb_xri, nb_ci, nb_g, k)
                if j < pr.body_end:
                    continue
                xij = xmi - w.x_mid[j]
                r2 = wp.dot(xij, xij)
                if r2 >= p.w_support_sq or r2 == F(0.0):
                    continue
                r = wp.sqrt(r2)
                gradw = (kern.dwdr(r, p.w_inv_h, p.w_kernel_norm) / r) * xij
                volj = pr.mass[j] / s.rho[j]
                amat += volj * wp.outer(gradw, -xij)
                total += (volj * (s.rho[j] - rhoi)) * gradw
        if wp.static(dim == 2):
            amat[2, 2] = F(1.0)
        grad = total
        if wp.determinant(amat) > F(RENORMALISE_MIN_DET):
            grad = wp.inverse(amat) * total
        w.density_gradient[i - pr.body_end] = grad

    return fluid_density_gradient


@functools.cache
def fluid_rates_kernel(f: Features):
    """The water's first pass (module text), over the water particles: x^{n+1}, rho^{n+1} and p^{n+1}."""
    F = f.F
    V = vec_type(F)
    P = sph_params_type(F)
    PR, BD, FL, WK = particles_struct(F), bodies_struct(F), fields_struct(F), work_struct(F)
    kern = water_kernel(F, f.water_kernel)
    NB = neighbor_struct(F)
    nb_home, nb_ref, nb_span, nb_pick = neighbor_access(f.dim, F, f.search, f.multires)
    renormalised = f.water_diffusion == "renormalised"
    substep = f.substep

    @wp.kernel(module="unique", enable_backward=False)
    def fluid_rates(
        tid_offset: int,
        pr: PR,
        bd: BD,
        s: FL,
        nbr: NB,
        p: P,
        # outputs
        out: FL,
        w: WK,
    ):
        i = wp.tid() + tid_offset
        half_dt = F(0.5) * p.dt
        vi = s.v[i] + half_dt * s.a[i]
        xmi = w.x_mid[i]
        rhoi = s.rho[i]
        div = F(0.0)
        diffusion = F(0.0)
        nb_ci = nb_home(nbr, i)
        nb_xri = nb_ref(nbr, i)
        for nb_g in range(nbr.groups):
            nb_span_g = nb_span(nbr, i, nb_ci, nb_g)
            for k in range(nb_span_g[0], nb_span_g[1]):
                j = nb_pick(nbr, i, nb_xri, nb_ci, nb_g, k)
                if j < 0:
                    continue
                xmj = w.x_mid[j]
                if wp.static(substep):
                    if j < pr.body_end:
                        # the ice's and the bodies' mean place over the water's step: half-way from where they were
                        # at its start to where the ice's steps within it have taken them
                        xmj = F(0.5) * (w.x_macro[j] + out.x[j])
                xij = xmi - xmj
                r2 = wp.dot(xij, xij)
                if r2 >= p.w_support_sq:
                    continue
                r = wp.sqrt(r2)
                dwdr = kern.dwdr(r, p.w_inv_h, p.w_kernel_norm)
                gradw = (dwdr / r) * xij
                vj = V()
                if j < pr.solid_count or j >= pr.body_end:
                    vj = s.v[j] + half_dt * s.a[j]
                else:
                    vj = bd.velocity[pr.body[j]]
                if wp.static(substep):
                    if j < pr.body_end:
                        vj = (out.x[j] - w.x_macro[j]) * p.w_inv_dt  # and their mean velocity over it
                rhoj = s.rho[j]
                volj = pr.mass[j] / rhoj
                div += volj * wp.dot(vi - vj, gradw)
                if j >= pr.body_end:
                    dynamic = F(0.0)
                    if wp.static(renormalised):
                        # what is left of the difference once the linear part, the renormalised gradients', is out
                        dynamic = (rhoj - rhoi) + F(0.5) * wp.dot(w.density_gradient[i - pr.body_end]
                                                                  + w.density_gradient[j - pr.body_end], xij)
                    else:
                        # the densities' dynamic parts: the hydrostatic difference rho0 g.x_ji / c0^2 left out
                        dynamic = (rhoj - rhoi) + p.w_rho0 * wp.dot(p.gravity, xij) / p.w_c0_sq
                    diffusion += volj * dynamic * (-dwdr) / r
        rho_new = rhoi + p.dt * (rhoi * div + F(2.0) * p.w_delta * p.w_h * p.w_c0 * diffusion)
        out.rho[i] = rho_new
        out.x[i] = s.x[i] + p.dt * vi
        w.pressure[i - pr.body_end] = p.w_c0_sq * (rho_new - p.w_rho0)

    return fluid_rates


@functools.cache
def fluid_momentum_kernel(f: Features):
    """The water's momentum pass (module text), over the water particles: a^{n+1} and v^{n+1}."""
    F = f.F
    V = vec_type(F)
    P = sph_params_type(F)
    PR, BD, FL, WK = particles_struct(F), bodies_struct(F), fields_struct(F), work_struct(F)
    pair = water_pair_func(F, f.water_kernel, True)
    wall_pressure = wall_pressure_func(F)
    NB = neighbor_struct(F)
    nb_home, nb_ref, nb_span, nb_pick = neighbor_access(f.dim, F, f.search, f.multires)

    @wp.kernel(module="unique", enable_backward=False)
    def fluid_momentum(
        tid_offset: int,
        pr: PR,
        bd: BD,
        s: FL,
        nbr: NB,
        kick: F,
        p: P,
        # outputs
        out: FL,
        w: WK,
    ):
        i = wp.tid() + tid_offset
        half_dt = F(0.5) * p.dt
        xi = out.x[i]
        vi = s.v[i] + half_dt * s.a[i]
        rhoi = out.rho[i]
        mi = pr.mass[i]
        voli = mi / rhoi
        pi = w.pressure[i - pr.body_end]
        force = V()
        nb_ci = nb_home(nbr, i)
        nb_xri = nb_ref(nbr, i)
        for nb_g in range(nbr.groups):
            nb_span_g = nb_span(nbr, i, nb_ci, nb_g)
            for k in range(nb_span_g[0], nb_span_g[1]):
                j = nb_pick(nbr, i, nb_xri, nb_ci, nb_g, k)
                if j < 0:
                    continue
                xij = xi - out.x[j]
                rhoj = out.rho[j]
                mj = pr.mass[j]
                if j >= pr.body_end:
                    vj = s.v[j] + half_dt * s.a[j]
                    force += pair.force(xij, vi - vj, voli, mj / rhoj, pi, w.pressure[j - pr.body_end], rhoi, rhoj, mi,
                                        mj, p)
                else:
                    # a wall or the ice: its pressure in this pair, carried over from this particle's (with a
                    # body's acceleration; the ice's, an explicit feedback of the water's inertia on light
                    # particles, would be unstable: icesph.boundaries.wall_pressure)
                    g_rel = p.gravity
                    if j >= pr.solid_count:
                        g_rel = p.gravity - bd.acceleration[pr.body[j]]
                    pj = wall_pressure(pi, rhoi, g_rel, -xij)
                    core_radius = p.w_ice_core_radius  # the ice and its clamps (the ice held fixed)
                    if j >= pr.strained_count:
                        core_radius = p.w_core_radius
                    force += pair.pressure_force(xij, voli, mj / rhoj, pi, pj, p, core_radius)
        acc = force / mi + p.gravity
        if p.settle_rate > F(0.0):
            if F(s.step[0] + 1) * p.step_dt < p.settle_end:
                acc -= p.settle_rate * vi
        if p.damp_length > F(0.0):
            depth = wp.max(p.damp_x_lo - xi[0], xi[0] - p.damp_x_hi)
            if depth > F(0.0):
                q = wp.min(depth / p.damp_length, F(1.0))
                acc -= (p.damp_rate * q * q) * vi
        vn = s.v[i] + kick * (s.a[i] + acc)
        out.a[i] = acc
        out.v[i] = vn
        speed = wp.length(vn)
        if not (speed <= p.w_speed_limit):
            w.unstable[0] = i + 1
        if kick > F(0.0):
            wp.atomic_max(w.water_speed, 0, speed)

    return fluid_momentum
