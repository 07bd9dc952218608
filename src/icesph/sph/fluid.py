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

A water-ice pair (the clamps, the ice held fixed, included) also carries a core repulsion,
:math:`K (1 - r/r_0)^2` along the pair for :math:`r < r_0`, with :math:`r_0` 0.6 of the mean of the two
spacings (a pair's distance at the start is that mean) and :math:`K = 0.1 \rho_w c_0^2\, dx_s^{d-1}`
(:func:`interface_core`), and where the water is coarser than the ice (``water.spacing_ratio = 2``) a pair of
water and a body particle too. A sheet thinner than the coarse water's kernel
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

The far face. Water coarser than the ice (``water.spacing_ratio = 2``, the 3D default) reaches 2 h_w = 8 ice
spacings, past the top of a sheet thinner than that. Above the sheet there is air, so a water particle under
it finds its kernel cut off there, as at a free surface: the pressure pair term then pushes it up into the
sheet, and the sheet, which takes that term's reaction, gets less of the water's pressure than its weight
would take from water at rest (a floe four ice particles thick sank by 3.3% of its draft in 2D and 7.0% in
3D). Where the water is coarser than the ice, the ice that is not there is put back for the water's kernel:
above each particle k of a top face (outward normal n_k, the negative of ``surface_dir``, within about 25
degrees of up) a column of k's cross-section dx^(d-1) rises from the face, x_s = x_k + dx/2 n_k, filled with ice
at the pressure a solid particle there would show the water (p_i + rho_i g.(x - x_i)). Ghost particles at the
ice's spacing up the column would sum grad W over the column; as an integral its part along n_k is exact,
(V_k / dx) W(|x_i - x_s|), one kernel value a column, and its part across the column, which cancels between the
columns on either side of a particle under a flat face, is dropped (:func:`ghost_column_func`). The water
particle takes the column's pressure force, never a pull, and k its reaction, and the column enters the water
particle's velocity divergence as moving with k, so that the push does the work that the density accounts
for (without that the water under a floe jittered at 0.1 m/s). A column's weight falls to zero as the normal
tilts from about 25 to 45 degrees off up (a floe's corners); a water particle's ``cover``
(``lateral`` and ``cover`` there) falls from 1 under the face to 0 a spacing beyond its last column, so that the water
beside a floe, whose kernel reaches over the floe's top through the air of its own free surface, takes none.
The columns assume a dry top: on a floe awash they add to the water on it. At the ice's spacing the water's
kernel (4 dx) spans a sheet four particles thick, the thinnest a shipped case runs on such water, and the
columns are off.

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

__all__ = ["water_kernel", "water_pair_func", "ghost_column_func", "interface_core", "fluid_density_gradient_kernel",
           "fluid_rates_kernel", "fluid_momentum_kernel"]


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


#: a face of the ice continues as ghosts where its outward normal is close to up (the top of a floe or a sheet;
#: not its corners and edges, beside which the water stands, nor its bottom, which it wets): a column's weight
#: rises from 0 where the normal's upward part is GHOST_MIN_UP to 1 where it is GHOST_FULL_UP
GHOST_MIN_UP = 0.7
GHOST_FULL_UP = 0.9


#: the 3-point Gauss-Legendre rule on [0, 1] (points, weights): the kernel's integral along a column of the far face
GAUSS_T1, GAUSS_T2, GAUSS_T3 = 0.1127016653792583, 0.5, 0.8872983346207417
GAUSS_W1, GAUSS_W2 = 0.2777777777777778, 0.4444444444444444


@functools.cache
def ghost_column_func(F, kernel: str = "cubic-spline"):
    """The far face (module text): the ice that a sheet thinner than the water's kernel lacks above particle k of
    its top face, as a column of k's cross-section dx^(d-1) from the face, x_s = x_k + dx/2 n_k, upwards along
    k's outward normal ``n_k`` (zero inside the ice), filled with ice at the pressure a solid particle there
    would show water particle w (:mod:`icesph.boundaries.wall_pressure`). Along the column the sum of grad W
    over ghosts at the ice's spacing becomes an integral whose part along n_k is exact:
    (V_k / dx) int_0^inf grad_w W(x_w - x_s - t n) dt . n = (V_k / dx) W(|x_w - x_s|); the part across the column
    is dropped (under a flat face it cancels between the columns on either side of w). Zero where n_k is not
    up (weight 0 to 1 from GHOST_MIN_UP to GHOST_FULL_UP), where k does not lie above w, or beyond the kernel.

    ``lateral(x_w, x_k, n_k, p) -> d``: how far across the column w lies from the column of k [m] where the
    column acts on w, else 1e30; ``cover(d_min, p)``: w's cover from the least of those, 1 - (d_min - dx/2) / dx
    clipped to [0, 1]: 1 under the floe, falling to 0 a spacing past its last column (the water beside a floe,
    whose kernel reaches over the floe's top through the air of its own free surface, takes no push);
    ``gradient(x_w, x_k, n_k, vol_k, cover, p) -> G``: the column's (V_k / dx) W_ws n_k times its weight and w's
    ``cover``, which w's density rate takes as (v_w - v_k).G, the column moving with k;
    ``force(x_w, x_k, n_k, vol_k, vol_w, p_w, rho_w, g, cover, p) -> f`` [N, per metre in 2D]: the pressure
    force on w, -V_w (V_k / dx) int_0^inf (p_w + P_g(t)) (-d/dt W) dt n_k, P_g(t) = p_w + rho_w g.(x_s + t n - x_w),
    the linear part by parts (W's integral along the column by three Gauss points), never below zero (a ghost
    pushes, it does not pull); its reaction belongs to k."""
    V = vec_type(F)
    P = sph_params_type(F)
    kern = water_kernel(F, kernel)
    wall_pressure = wall_pressure_func(F)

    @wp.func
    def facing(x_w: V, x_k: V, n_k: V, p: P) -> F:
        # the column's weight for w before w's cover: 0 where k does not lie above w, else rising with n_k's up
        if wp.dot(n_k, x_k - x_w) <= F(0.0):
            return F(0.0)
        return wp.clamp((wp.dot(n_k, p.w_up) - F(GHOST_MIN_UP)) / F(GHOST_FULL_UP - GHOST_MIN_UP), F(0.0), F(1.0))

    @wp.func
    def weight_of(x_w: V, x_k: V, n_k: V, cover: F, p: P) -> F:
        if cover <= F(0.0):
            return F(0.0)
        return cover * facing(x_w, x_k, n_k, p)

    @wp.func
    def lateral(x_w: V, x_k: V, n_k: V, p: P) -> F:
        if facing(x_w, x_k, n_k, p) <= F(0.0):
            return F(1.0e30)
        d = x_k - x_w
        return wp.length(d - wp.dot(d, n_k) * n_k)

    @wp.func
    def cover(lateral_min: F, p: P) -> F:
        return wp.clamp(F(1.5) - lateral_min / p.cell, F(0.0), F(1.0))

    @wp.func
    def gradient(x_w: V, x_k: V, n_k: V, vol_k: F, cover: F, p: P) -> V:
        weight = weight_of(x_w, x_k, n_k, cover, p)
        if weight <= F(0.0):
            return V()
        d = x_w - (x_k + (F(0.5) * p.cell) * n_k)
        r2 = wp.dot(d, d)
        if r2 >= p.w_support_sq:
            return V()
        return (weight * vol_k / p.cell * kern.w(wp.sqrt(r2), p.w_inv_h, p.w_kernel_norm)) * n_k

    @wp.func
    def force(x_w: V, x_k: V, n_k: V, vol_k: F, vol_w: F, p_w: F, rho_w: F, g: V, cover: F, p: P) -> V:
        weight = weight_of(x_w, x_k, n_k, cover, p)
        if weight <= F(0.0):
            return V()
        x_s = x_k + (F(0.5) * p.cell) * n_k
        d = x_s - x_w
        r2 = wp.dot(d, d)
        if r2 >= p.w_support_sq:
            return V()
        w0 = kern.w(wp.sqrt(r2), p.w_inv_h, p.w_kernel_norm)
        # where the column leaves the kernel: (s + t)^2 + rho^2 = (2h)^2
        s_n = wp.dot(d, n_k)
        t_max = wp.sqrt(wp.max(p.w_support_sq - (r2 - s_n * s_n), F(0.0))) - s_n
        # int_0^t_max W dt, by three Gauss points
        h_inv, norm = p.w_inv_h, p.w_kernel_norm
        along = t_max * (F(GAUSS_W1) * kern.w(wp.length(d + (F(GAUSS_T1) * t_max) * n_k), h_inv, norm)
                         + F(GAUSS_W2) * kern.w(wp.length(d + (F(GAUSS_T2) * t_max) * n_k), h_inv, norm)
                         + F(GAUSS_W1) * kern.w(wp.length(d + (F(GAUSS_T3) * t_max) * n_k), h_inv, norm))
        # int (p_w + P_g) (-dW/dt) dt = (p_w + P_g(0)) W(0) + rho_w (g.n) int W dt
        push = (p_w + wall_pressure(p_w, rho_w, g, d)) * w0 + rho_w * wp.dot(g, n_k) * along
        return (-weight * vol_w * vol_k / p.cell * wp.max(push, F(0.0))) * n_k

    return DeviceFunctions(force=force, gradient=gradient, lateral=lateral, cover=cover)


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
    ghosts = f.water_ghosts
    column = ghost_column_func(F, f.water_kernel)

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
        lateral_min = F(1.0e30)  # the far face: how near w lies to a column above it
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
                if wp.static(ghosts):
                    if j < pr.solid_count:
                        lateral_min = wp.min(lateral_min, column.lateral(xmi, xmj, -w.surface_dir[j], p))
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
                if wp.static(ghosts):
                    if j < pr.solid_count:
                        # the far face's columns (w's cover of the last step: this pass renews it below)
                        div += wp.dot(vi - vj, column.gradient(xmi, xmj, -w.surface_dir[j], volj,
                                                               w.ghost_cover[i - pr.body_end], p))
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
        if wp.static(ghosts):
            w.ghost_cover[i - pr.body_end] = column.cover(lateral_min, p)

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
    ghost_force = ghost_column_func(F, f.water_kernel).force
    ghosts = f.water_ghosts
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
                    if wp.static(ghosts):
                        if j < pr.solid_count:
                            force += ghost_force(xi, out.x[j], -w.surface_dir[j], mj / rhoj, voli, pi, rhoi,
                                                 p.gravity, w.ghost_cover[i - pr.body_end], p)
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
