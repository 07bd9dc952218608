r"""The solver: one explicit, second-order (velocity-Verlet, kick-drift-kick) step.

Given :math:`x^n, v^n, a^n, \rho^n, \sigma^n` (``state_in``), one step computes

1. :math:`v^{n+1/2} = v^n + \tfrac{\Delta t}{2} a^n` (formed on the fly where it is needed);
2. on the mid-step separations :math:`x^n_{ij} + \tfrac{\Delta t}{2} v^{n+1/2}_{ij}`, with the neighbour list
   built at the end of the previous step: the velocity gradient :math:`L^{n+1/2}`,
   :math:`\rho^{n+1} = \rho^n + \Delta t\,\dot\rho`, and
   :math:`x^{n+1} = x^n + \Delta t\,(v^{n+1/2} + \text{XSPH})` (:mod:`icesph.sph.rates`);
3. the constitutive update :math:`\sigma^{n+1} = \sigma^n + \Delta t\,\dot\sigma(\sigma^n, L^{n+1/2})`
   (:mod:`icesph.materials.kernels`);
4. the neighbour list at :math:`x^{n+1}` (:mod:`icesph.neighbors`; rebuilt only when a particle has moved
   more than half the skin), shared by step 5 and by step 2 of the next step;
5. the dummy-particle stresses by Eq. 9 (:mod:`icesph.boundaries.dummy`);
6. :math:`a^{n+1}` from the momentum equation and :math:`v^{n+1} = v^{n+1/2} + \tfrac{\Delta t}{2}a^{n+1}`
   (:mod:`icesph.sph.momentum`).

Water particles take the same steps in passes of their own (:mod:`icesph.sph.fluid`): their positions,
density and pressure after step 2, what the walls and the ice show them (Adami et al.'s pressure) in steps
5 and 6, their momentum after the ice's, which has formed the ice's wall pressure, and the water's load
on the bodies with the ice's. One time step serves every phase, the smallest of the ice's and the water's
(:func:`stable_time_step`), unless the ice takes several steps within each of the water's
(:mod:`icesph.integration.multirate`): one :meth:`Solver.step` is then the water's step, made of the ice's.

For a linear elastic solid this is the Störmer-Verlet scheme: second order and symplectic (the energy test
checks that). Taking the rates on the mid-step separations is what keeps the strain second order too: on the
start-of-step ones the plate's period moved linearly with dt, by 3.6e-4 between cfl = 0.3 and 0.6; now by
7e-6 (docs/results/plate_timestep.md; test_shipped_cases halves dt). :meth:`Solver.step` replays a recorded launch plan (:mod:`icesph.integration.launcher`): no allocation,
no host copy, no branch on device data, so it can be captured into a CUDA graph (:meth:`Solver.capture`).
"""

from __future__ import annotations

import contextlib
import math
from dataclasses import dataclass

import numpy as np
import warp as wp

from ..bodies.forces import body_impulse_kernel
from ..bodies.motion import body_motion_kernel, step_counter_kernel
from ..boundaries.dummy import dummy_stress_kernel
from ..materials.kernels import constitutive_kernel
from ..memory import free_bytes, reachable_arrays
from ..neighbors import NeighborList
from ..sph.fluid import fluid_density_gradient_kernel, fluid_momentum_kernel, fluid_rates_kernel, interface_core
from ..sph.kernel_function import kernel_normalisation, kernel_value, wendland_normalisation
from ..sph.momentum import momentum_kernel
from ..sph.params import Features, sph_params_type
from ..sph.rates import midstep_kernel, rates_kernel
from ..sph.work import CARRIED, allocate_work, work_struct
from ..state import Model, State, fields_struct
from ..types import vec_type
from ..water.buoyancy import Water, up_axis
from .launcher import LaunchPlan
from .multirate import macro_start_kernel, time_steps, water_carry_kernel

__all__ = ["FluidOptions", "NeighborTableTooLarge", "Solver", "SolverOptions", "neighbor_capacities", "run_features",
           "stable_time_step", "step_kernels", "time_steps"]


class NeighborTableTooLarge(MemoryError):
    """The neighbour table of ``search = "list"`` would not fit in the device's free memory."""

    def __init__(self, particles: int, width: int, table_bytes: int, free: int, device: str):
        self.particles, self.width, self.table_bytes, self.free, self.device = particles, width, table_bytes, free, device
        super().__init__(f"the neighbour table of {particles} particles, rows of up to {width} entries, takes "
                         f"{table_bytes / 1e9:.3g} GB, and {device} has {free / 1e9:.3g} GB free")


#: the share of the free memory the neighbour table may take (the rest of a run needs about as much again)
TABLE_SHARE = 0.5


@dataclass(frozen=True, kw_only=True)
class SolverOptions:
    """Numerical options of the SPH solid solver (defaults: the reference paper's values). Each option a case
    file sets has the name of its key in ``[numerics]`` (:class:`icesph.config.schema.Numerics`).

    cfl: Courant number on the P-wave speed [-]; viscosity_alpha, viscosity_beta: Monaghan artificial
    viscosity [-]; artificial_stress_epsilon, artificial_stress_exponent: artificial stress epsilon and
    exponent n (paper: 0.3, 4; default 0: it feeds energy into a loaded solid, see docs/design.md);
    xsph_epsilon: XSPH epsilon-bar (paper: 0.1); velocity_gradient: "sph" (the SPH gradient, kernel-corrected when
    kernel_correction is on: with the corrected Eq. 6 it forms the variationally consistent pair) or "sfdi"
    (paper Eq. 8); gravity [m/s^2];
    max_neighbors: capacity of each particle's neighbour list (None: from the model, :func:`neighbor_capacities`);
    kernel_correction: multiply the stress terms of Eq. 6 by the kernel-gradient correction matrix;
    neighbor_skin: Verlet skin of the neighbour list, as a fraction of h (0: rebuild every step);
    water: the water the ice floats in (:class:`icesph.water.Water`; None: none), which needs gravity;
    hourglass: coefficient zeta of the hourglass control (:mod:`icesph.sph.momentum`; 0: off);
    contact_normal: "body" or "ice", the normal a frictionless contact pushes along
    (:func:`icesph.sph.pair.contact_normal_func`); neighbor_search: "list" (each particle's neighbours
    stored at a build) or "cells" (found again from the cell table by every pair pass: no table, the same
    figures; :mod:`icesph.neighbors.access`).
    """

    cfl: float = 0.3
    viscosity_alpha: float = 1.0
    viscosity_beta: float = 1.0
    artificial_stress_epsilon: float = 0.0
    artificial_stress_exponent: int = 4
    xsph_epsilon: float = 0.1
    velocity_gradient: str = "sph"
    gravity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    max_neighbors: int | None = None
    kernel_correction: bool = True
    neighbor_skin: float = 0.2
    water: Water | None = None
    hourglass: float = 0.0
    contact_normal: str = "body"
    neighbor_search: str = "list"
    fluid: FluidOptions | None = None


@dataclass(frozen=True, kw_only=True)
class FluidOptions:
    """Numerical options of the water particles (:mod:`icesph.sph.fluid`).

    cfl: Courant number on the water's sound speed [-]; damping_x: the inner edges (lo, hi) of the damping
    zones at the tank's two ends along x [m]; damping_length: their length [m] (0: none); damping_rate: the
    velocity's relaxation rate at their outer edges [1/s]; settling_rate: every water particle's velocity
    relaxes at this rate [1/s] until settling_time [s] (to reach a static state; 0: none); ice_substeps: the
    ice's steps within one of the water's, 1, a number or "auto" (:func:`icesph.integration.multirate.time_steps`)."""

    cfl: float = 0.25
    damping_x: tuple[float, float] = (-math.inf, math.inf)
    damping_length: float = 0.0
    damping_rate: float = 0.0
    settling_rate: float = 0.0
    settling_time: float = 0.0
    ice_substeps: int | str = 1


def stable_time_step(model: Model, cfl: float, max_speed: float = 0.0, water_cfl: float = 0.25) -> float:
    """dt = cfl * h / (c_p + |v|_max), with c_p the P-wave speed of the ice [s]; with water particles the
    smaller of that and water_cfl * h_w / (c_0 + |v|_max), c_0 the water's sound speed: one step for every
    phase (:func:`icesph.integration.multirate.time_steps` with one ice step)."""
    return time_steps(model, cfl, max_speed, water_cfl, 1)[0]


def _default_max_neighbors(dim: int, h_over_dx: float) -> int:
    # lattice count inside the support 2h, times a margin for compression and clumping
    r = 2.0 * h_over_dx
    ideal = math.pi * r * r if dim == 2 else 4.0 / 3.0 * math.pi * r**3
    return int(math.ceil(1.6 * ideal / 8.0) * 8)


#: whether the neighbour list marks the clamps' and bodies' rows that meet the ice, so that the passes that only
#: take the ice skip the rest (most of a hull's and a tank's particles: :func:`icesph.neighbors.access.meets_solid_func`);
#: a test turns it off to show that the skip changes no figure
MARK_SOLID_ROWS = True

#: whether water coarser than the ice sees the far face's columns above a thin sheet (:mod:`icesph.sph.fluid`);
#: the benchmark turns it off to time what they cost
FAR_FACE = True

#: capacity of the neighbour lists over the most neighbours a particle has at the start: room for the
#: compression and the contacts a run brings (ice compresses by well under 1%; pieces that meet stay at about
#: the lattice's density); an overflow stops the run and says so (:meth:`Solver.check`)
NEIGHBOR_MARGIN = 1.3


def _water_radius(model: Model) -> float | None:
    """The water pairs' cut-off 2 h_w where the water's spacing differs from the ice's, else None."""
    if model.water is None or not model.water.smoothing_length > model.smoothing_length * (1.0 + 1e-9):
        return None
    return 2.0 * model.water.smoothing_length


def neighbor_capacities(model: Model, options: SolverOptions) -> tuple[int, int]:
    """Entries per particle of the neighbour table, (the ice's and the bodies' rows, the water's rows):
    ``options.max_neighbors`` for both if given, else for each the most neighbours any of its particles has at
    the reference positions times :data:`NEIGHBOR_MARGIN`, rounded up to a multiple of 8, and at most the
    lattice estimate with its margin of 1.6 (the table is the largest array of a run: 56% of its memory in 3D
    with the lattice estimate), never below the start's own peak. With water at a larger spacing the rows
    differ: a particle at the interface meets both phases' neighbours, so the lattice cap counts both, half of
    its support in each, and a water particle reaches 2 h_w, eight times the ice's volume in 3D at twice the
    spacing; each phase's rows get their own width, so the ice's and the bodies' rows are not as wide as the
    water's."""
    if options.max_neighbors:
        return options.max_neighbors, options.max_neighbors
    h = model.smoothing_length
    skin = options.neighbor_skin * h
    ice_reach = 2.0 * h + skin
    cap = _default_max_neighbors(model.dim, ice_reach / (2.0 * model.spacing))
    caps = [cap, cap]
    water_radius = _water_radius(model)
    if water_radius is not None:
        # a particle against the other phase: half its support among each phase's particles (with the lattice
        # estimate's margin; one cap of twice the ice's, which a 2D water particle under a sheet at twice the
        # ice's spacing already exceeded at t = 0: 118 against 96). A water particle reaches 2 h_w among both; an
        # ice or body particle reaches 2 h among its own and 2 h_w among the water's
        reach = water_radius + skin

        def lattice(r, dx):
            return 0.5 * _default_max_neighbors(model.dim, r / (2.0 * dx))

        water = lattice(reach, model.spacing) + lattice(reach, model.water.spacing)
        solid = lattice(ice_reach, model.spacing) + lattice(reach, model.water.spacing)
        caps = [max(cap, int(math.ceil(solid / 8.0) * 8)), max(cap, int(math.ceil(water / 8.0) * 8))]
    peaks = NeighborList.peak_counts(model.particle_x0, model.dim, model.scalar, 2.0 * h, skin,
                                     water_start=model.body_end, water_radius=water_radius)
    if model.water is None or model.water_count == 0:
        peaks = (peaks[0], peaks[0])
    # never below the start's own peak: a table that cannot hold the layout it starts from overflows at once
    return tuple(max(min(c, int(math.ceil(NEIGHBOR_MARGIN * max(p, 1) / 8.0) * 8)), int(math.ceil(p / 8.0) * 8))
                 for c, p in zip(caps, peaks))


def run_features(model: Model, options: SolverOptions, substeps: int = 1) -> Features:
    """The compile-time features (:class:`icesph.sph.params.Features`) of a run of ``model`` with ``options``,
    the ice taking ``substeps`` steps within each of the water's."""
    return Features(
        dim=model.dim, F=model.scalar, gradient=options.velocity_gradient, kernel_correction=options.kernel_correction,
        artificial=options.artificial_stress_epsilon > 0.0, hourglass=options.hourglass > 0.0,
        friction=any(b.friction_coefficient > 0.0 for b in model.bodies), buoyancy=options.water is not None,
        water=model.water is not None, multires=_water_radius(model) is not None, loads=model.has_loads,
        search=options.neighbor_search, water_kernel=model.water.kernel if model.water is not None else "cubic-spline",
        water_diffusion=model.water.material.diffusion_form if model.water is not None else "fourtakas",
        # the far face's ghosts where the coarse water's kernel reaches past a sheet: at the ice's spacing the
        # kernel (4 dx) spans a sheet four particles thick, the thinnest a shipped case runs with water
        water_ghosts=(FAR_FACE and model.water is not None and model.solid_count > 0
                      and model.water.spacing > model.spacing * (1.0 + 1e-9)),
        substep=substeps > 1 and model.water is not None,
    )


def step_kernels(features: Features, material) -> dict:
    """The kernels a step of a run with ``features`` and the ice's ``material`` (None: no ice) launches
    (the neighbour list's come from :mod:`icesph.neighbors`), by name: the one place that picks the
    specialisations, so that :class:`Solver` and the ahead-of-time CUDA build (tests/test_cuda_build.py)
    agree."""
    f = features
    kernels = {
        "midstep": midstep_kernel(f.F),
        "rates": rates_kernel(f),
        "dummy_stress": dummy_stress_kernel(f),
        "momentum": momentum_kernel(f),
        "body_motion": body_motion_kernel(f.F),
        "step_counter": step_counter_kernel(),
        "body_impulse": body_impulse_kernel(f),
    }
    if material is not None:
        kernels["constitutive"] = constitutive_kernel(f, material.device(f.F))
    if f.water:
        kernels["fluid_rates"] = fluid_rates_kernel(f)
        if f.water_diffusion == "renormalised":
            kernels["fluid_density_gradient"] = fluid_density_gradient_kernel(f)
        kernels["fluid_momentum"] = fluid_momentum_kernel(f)
    if f.substep:
        kernels["water_carry"] = water_carry_kernel(f.F)
        kernels["macro_start"] = macro_start_kernel(f.F)
    return kernels


class Solver:
    """Advance a :class:`~icesph.state.State` of ``model`` by fixed steps of ``dt``, within each of which the
    ice takes ``substeps`` steps of ``dt / substeps`` where there are water particles
    (:mod:`icesph.integration.multirate`)."""

    def __init__(self, model: Model, options: SolverOptions, dt: float, substeps: int = 1):
        self.model = model
        self.options = options
        self.dt = dt
        F = model.scalar
        self.F = F
        dev = model.device
        n = model.particle_count
        h = model.smoothing_length
        mat = model.material
        self.features = run_features(model, options, substeps)
        #: the ice's steps within one of the solver's, and their length [s]
        self.substeps = substeps if self.features.substep else 1
        self.sub_dt = dt / self.substeps
        if mat is not None:
            self._material_params = mat.device_params(F)
        #: the ice's (and, with one step for both, the water's) parameters; with the ice's steps inside the
        #: water's also those of the ice's steps between the water's (no water pairs) and the water's own
        self.params = self._build_params(self.sub_dt, water_dt=dt)
        self.params_between = self._build_params(self.sub_dt, water_dt=dt, water_pairs=False)
        self.params_water = self._build_params(dt, step_dt=self.sub_dt) if self.substeps > 1 else self.params
        self._third: State | None = None
        self.speed_limit = F(mat.p_wave_speed if mat is not None else 0.0)

        skin = options.neighbor_skin * h
        listed = options.neighbor_search == "list"
        max_nbr, water_nbr = neighbor_capacities(model, options) if listed else (0, 0)
        if listed:  # say so before allocating, rather than fail inside an allocation
            free = free_bytes(dev)
            table = 4 * (model.body_end * max_nbr + (n - model.body_end) * water_nbr)
            if free is not None and table > TABLE_SHARE * free:
                raise NeighborTableTooLarge(n, max(max_nbr, water_nbr), table, free, str(dev))
        self.neighbors = NeighborList(n, model.dim, F, 2.0 * h, max_nbr, dev, skin=skin,
                                      search=options.neighbor_search, water_start=model.body_end,
                                      water_radius=_water_radius(model), water_max_neighbors=water_nbr,
                                      solid_end=model.solid_count if MARK_SOLID_ROWS else 0)
        #: the work arrays by name (:func:`icesph.sph.work.allocate_work`), each also an attribute of the solver
        #: (``solver.grad_v``, ...), and bundled in :attr:`work`, the struct every kernel of a step receives
        self.arrays = allocate_work(model, self.features)
        self.work = work_struct(F)()
        for name, arr in self.arrays.items():
            setattr(self.work, name, arr)
        for name in work_struct(F).vars:
            setattr(self, name, self.arrays.get(name))
        self._scratch_step = wp.zeros(1, dtype=wp.int32, device=dev)
        if self.features.buoyancy and options.water.dry_top:
            self.dry_top.fill_(1)

        k = step_kernels(self.features, mat)
        self.kernels = k
        self._graphs: dict = {}
        self._plans: dict = {}
        self._plan_states: list = []

    def _build_params(self, dt: float, step_dt: float | None = None, water_dt: float | None = None,
                      water_pairs: bool = True):
        """The parameters of a pass stepping by ``dt``; ``step_dt``: the time of one count of the step counter
        (default dt), ``water_dt``: the water's step (default dt), ``water_pairs``: whether it takes the
        water's pairs."""
        F, model, options, mat = self.F, self.model, self.options, self.model.material
        h = model.smoothing_length
        p = sph_params_type(F)()
        p.h = F(h)
        p.inv_h = F(1.0 / h)
        p.kernel_norm = F(kernel_normalisation(model.dim, h))
        p.support_sq = F(4.0 * h * h)
        p.inv_w_dx = F(1.0 / kernel_value(model.dim, model.spacing, h))
        p.visc_alpha = F(options.viscosity_alpha)
        p.visc_beta = F(options.viscosity_beta)
        p.sound_speed = F(mat.bulk_sound_speed if mat is not None else 0.0)
        p.stress_eps = F(options.artificial_stress_epsilon)
        p.stress_n = options.artificial_stress_exponent
        p.xsph_eps = F(options.xsph_epsilon)
        p.hourglass = F(options.hourglass)
        p.ice_normal = 1 if options.contact_normal == "ice" else 0
        p.dt = F(dt)
        water_dt = dt if water_dt is None else water_dt
        p.step_dt = F(dt if step_dt is None else step_dt)
        p.water_dt = F(water_dt)
        p.water_pairs = 1 if water_pairs else 0
        p.w_inv_dt = F(1.0 / water_dt if water_dt > 0.0 else 0.0)
        p.gravity = vec_type(F)(*[F(g) for g in options.gravity])
        p.load_t_start = F(model.load_window[0])
        p.load_t_end = F(model.load_window[1])
        p.load_ramp = F(model.load_ramp)
        p.load_x0, p.load_speed, p.load_half_width, p.load_move_start, p.load_accel_time = (
            F(v) for v in model.load_motion)
        V = vec_type(F)
        w = options.water
        p.cell = F(model.spacing)
        p.dry_area = F(model.spacing ** (model.dim - 1))
        if w is None:
            p.water_on = 0
            p.up = V()
            p.current = V()
        else:
            up, g_mag = up_axis(options.gravity)
            p.water_on = 1
            p.water_level = F(w.level)
            p.water_density = F(w.density)
            p.up = V(*[F(c) for c in up])
            p.g_mag = F(g_mag)
            p.drag_linear = F(w.drag_linear)
            p.drag_quadratic = F(w.drag_quadratic)
            p.current = V(*[F(c) for c in w.current])
        ph = model.water
        if ph is not None:
            fluid = options.fluid or FluidOptions()
            hw = max(ph.smoothing_length, h)
            p.w_h = F(hw)
            p.w_inv_h = F(1.0 / hw)
            norm = wendland_normalisation if ph.kernel == "wendland-c2" else kernel_normalisation
            p.w_kernel_norm = F(norm(model.dim, hw))
            p.w_support_sq = F(4.0 * hw * hw)
            p.w_rho0 = F(ph.material.density)
            p.w_c0 = F(ph.material.sound_speed)
            p.w_c0_sq = F(ph.material.sound_speed ** 2)
            p.w_alpha = F(ph.material.viscosity_alpha)
            p.w_delta = F(ph.material.diffusion)
            p.w_speed_limit = F(ph.material.sound_speed)
            ice_core_radius, core_radius, core_force = interface_core(model)
            p.w_ice_core_radius = F(ice_core_radius)
            p.w_core_radius = F(core_radius)
            p.w_core_force = F(core_force)
            # up, against gravity (none without it: no face is a top, and the ghosts are off)
            up = up_axis(options.gravity)[0] if any(g != 0.0 for g in options.gravity) else (0.0, 0.0, 0.0)
            p.w_up = V(*[F(c) for c in up])
            lo, hi = fluid.damping_x
            big = 1.0e30
            p.damp_x_lo = F(max(lo, -big))
            p.damp_x_hi = F(min(hi, big))
            p.damp_length = F(fluid.damping_length)
            p.damp_rate = F(fluid.damping_rate)
            p.settle_rate = F(fluid.settling_rate)
            p.settle_end = F(fluid.settling_time)
        return p

    # -- the pieces of a step -------------------------------------------------------------------------
    # the kinds of step (``mode``): "whole" (every phase by one step), and with the ice's steps inside the
    # water's "first" and "between" (the ice alone, the water carried over; the first also keeps where the
    # ice is at the water step's start) and "last" (the ice's step, then the water's)
    def _ice_params(self, mode: str):
        """The parameters of the ice's passes in a step of ``mode``: without the water's pairs between the
        water's steps."""
        return self.params_between if mode in ("first", "between") else self.params

    def _plan_kinematics(self, plan: LaunchPlan, s_in: State, s_out: State, params, water_params,
                         mode: str = "whole") -> None:
        """Velocity gradient, density and positions at the new step, then the constitutive update."""
        m, nb, k, w = self.model, self.neighbors, self.kernels, self.work
        pr, bd = m.view()
        fin, fout = s_in.view(), s_out.view()
        water = self.features.water and mode in ("whole", "last")
        plan.add(k["body_motion"], len(m.bodies), [s_in.step, params.dt], [bd])
        if mode == "whole":
            plan.add(k["midstep"], m.particle_count, [pr, bd, fin, params], [w], offset=0)
        else:
            if mode == "first":
                plan.add(k["macro_start"], m.body_end, [fin], [w], offset=0)
            plan.add(k["midstep"], m.body_end, [pr, bd, fin, params], [w], offset=0)
            if mode == "last":
                plan.add(k["midstep"], m.water_count, [pr, bd, fin, water_params], [w], offset=m.body_end)
            else:
                plan.add(k["water_carry"], m.water_count, [fin], [fout], offset=m.body_end)
        plan.add(k["rates"], m.body_end, [pr, bd, fin, nb.access, params], [fout, w], offset=0)
        if water and "fluid_density_gradient" in k:
            plan.add(k["fluid_density_gradient"], m.water_count, [pr, fin, nb.access, water_params], [w],
                     offset=m.body_end)
        if water:
            plan.add(k["fluid_rates"], m.water_count, [pr, bd, fin, nb.access, water_params], [fout, w],
                     offset=m.body_end)
        if "constitutive" in k:
            plan.add(k["constitutive"], m.strained_count, [fin, params, self._material_params], [fout, w], offset=0)

    def _plan_forces(self, plan: LaunchPlan, s_in: State, s_out: State, kick: float, fout, params,
                     mode: str = "whole", water_kick: float | None = None) -> None:
        """Neighbours, what the walls show the other phases, and the accelerations at ``s_out``'s positions
        and stresses (``fout``: the view of ``s_out`` the momentum pass writes its step counter through;
        ``water_kick``: the water's half step, default ``kick``)."""
        m, nb, k, w = self.model, self.neighbors, self.kernels, self.work
        pr, bd = m.view()
        fin = s_in.view()
        ice_params = self._ice_params(mode)
        nb.add_to_plan(plan, s_out.particle_x)
        if m.solid_count:  # Eq. 9 interpolates the ice's stress: without ice the dummies have none to take
            plan.add(k["dummy_stress"], m.dummy_count, [pr, nb.access, ice_params], [fout, w], offset=m.strained_count)
        plan.add(k["momentum"], m.solid_count, [pr, bd, fin, nb.access, self.F(kick), self.speed_limit, ice_params],
                 [fout, w], offset=0)
        if self.features.water and mode in ("whole", "last"):
            plan.add(k["fluid_momentum"], m.water_count,
                     [pr, bd, fin, nb.access, self.F(kick if water_kick is None else water_kick), self.params_water],
                     [fout, w], offset=m.body_end)
        plan.add(k["body_impulse"], m.body_end - m.solid_count, [pr, bd, fin, nb.access, params], [fout, w],
                 offset=m.solid_count)
        plan.add(k["step_counter"], 1, [s_in.step], [fout.step])

    def set_dry_top(self, mask) -> None:
        """Which ice particles keep a dry top face (bool (solid_count,)); e.g. the intact sheet but not the
        broken pieces, which the water floods. Without water or with ``water.dry_top`` off: ignored."""
        if self.options.water is None or not self.options.water.dry_top:
            return
        self.dry_top.assign(np.asarray(mask, dtype=np.int32))

    def carried(self) -> dict[str, wp.array]:
        """The arrays besides the State that one step leaves for the next, by name: what a checkpoint keeps
        (:mod:`icesph.io.checkpoint`) so that a resumed run goes on bit for bit. The work arrays of
        :data:`icesph.sph.work.CARRIED` that this run has, and the neighbour list with the positions it was
        built at."""
        nb = self.neighbors
        out = {name: self.arrays[name] for name in CARRIED if name in self.arrays}
        out.update(nbr_count=nb.count, nbr_index=nb.index, nbr_x_ref=nb.x_ref)
        return out

    def prime(self, state: State, scratch: State) -> State:
        """Prepare a fresh state for stepping: neighbour list, correction matrices, dummy stresses,
        artificial stress and a^0. Returns the primed state (``scratch``, a copy of ``state`` plus these)."""
        scratch.copy_from(state)
        self.neighbors.build(state.particle_x)
        plan = LaunchPlan(self.model.device)
        still = self._build_params(0.0)
        # the priming evaluation must not advance the step counter: its momentum pass writes it to a scratch
        view = fields_struct(self.F)()
        for name in fields_struct(self.F).vars:
            setattr(view, name, getattr(scratch.view(), name))
        view.step = self._scratch_step
        mode = "whole"
        if self.substeps > 1:  # the water's step with the ice's: where the ice is now is its start
            mode = "last"
            plan.add(self.kernels["macro_start"], self.model.body_end, [state.view()], [self.work], offset=0)
        self._plan_kinematics(plan, state, scratch, still, still, mode)
        self._plan_forces(plan, state, scratch, 0.0, view, still, mode)
        plan.run()
        if self.substeps > 1:
            # the third state of the ice's steps (:meth:`_step_plans`), sharing the in-place fields; a copy,
            # since no step writes the bodies' densities: each state holds them from the start
            self._third = State.allocate(self.model.particle_count, self.F, self.model.device, like=scratch,
                                         strained=self.model.body_end)
            self._third.copy_from(scratch)
        return scratch

    def _step_plan(self, s_in: State, s_out: State, mode: str = "whole") -> LaunchPlan:
        key = (id(s_in), id(s_out)) if mode == "whole" else (mode, id(s_in), id(s_out))
        plan = self._plans.get(key)
        if plan is None:
            plan = LaunchPlan(self.model.device)
            ice = self._ice_params(mode)
            self._plan_kinematics(plan, s_in, s_out, ice, self.params_water, mode)
            self._plan_forces(plan, s_in, s_out, 0.5 * self.sub_dt, s_out.view(), ice, mode, water_kick=0.5 * self.dt)
            plan.compile()  # CPU: record as CPU graphs (no-op on CUDA, which captures below)
            self._plans[key] = plan
            self._plan_states.extend((s_in, s_out))  # keep the arrays a plan refers to alive
        return plan

    def _step_plans(self, s_in: State, s_out: State) -> list[LaunchPlan]:
        """The plans of one step from ``s_in`` into ``s_out``: one, or with the ice's steps inside the water's,
        one per ice step, through a third state so that the last one ends in ``s_out``."""
        k = self.substeps
        if k == 1:
            return [self._step_plan(s_in, s_out)]
        if self._third is None:
            raise RuntimeError("Solver.prime must prepare the first state before sub-stepped steps")
        plans, src = [], s_in
        for i in range(k):
            dst = s_out if (k - 1 - i) % 2 == 0 else self._third
            plans.append(self._step_plan(src, dst, "first" if i == 0 else "last" if i == k - 1 else "between"))
            src = dst
        return plans

    def step(self, s_in: State, s_out: State) -> None:
        """Advance ``s_in`` by one step into ``s_out`` (the caller swaps them)."""
        graph = self._graphs.get((id(s_in), id(s_out)))
        if graph is not None:
            wp.capture_launch(graph)
            return
        for plan in self._step_plans(s_in, s_out):
            plan.run()

    @contextlib.contextmanager
    def preserved(self, *states: State):
        """Within it, steps may run for their side effects (compiling, first-use allocations); on leaving,
        every array of the model, the solver (its neighbour list included) and ``states`` holds again what it
        held on entering (kept on the host meanwhile)."""
        arrays = reachable_arrays({"model": self.model, "solver": self, **{f"state{k}": s for k, s in enumerate(states)}})
        saved = {path: a.numpy().copy() for path, a in arrays.items()}
        try:
            yield
        finally:
            for path, a in arrays.items():
                a.assign(saved[path])

    def capture(self, s_a: State, s_b: State) -> bool:
        """On a CUDA device, record the steps a->b and b->a as CUDA graphs, which :meth:`step` then replays;
        returns whether it did. The states and the solver are left as they were (:meth:`preserved`)."""
        if not wp.get_device(self.model.device).is_cuda:
            return False
        with self.preserved(s_a, s_b):
            for s_in, s_out in ((s_a, s_b), (s_b, s_a)):
                plans = self._step_plans(s_in, s_out)
                for plan in plans:
                    plan.run()  # warm up: first-use allocations (e.g. the radix sort's scratch) happen outside
                with wp.ScopedCapture(device=self.model.device) as cap:
                    for plan in plans:
                        plan.run()
                self._graphs[(id(s_in), id(s_out))] = cap.graph
        return True

    def drop_graphs(self) -> None:
        """Forget the captured graphs: :meth:`step` launches kernel by kernel again."""
        self._graphs.clear()

    def check(self) -> int:
        """Host sync: 0 if all is well, else 1 + index of a particle whose velocity blew up (or -1 - index
        of one whose neighbour list overflowed)."""
        bad = int(self.unstable.numpy()[0])
        if bad:
            return bad
        over = int(self.neighbors.overflow.numpy()[0])
        return -over if over else 0
