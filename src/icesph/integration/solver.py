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
from ..bodies.motion import body_motion_kernel
from ..boundaries.dummy import dummy_stress_kernel
from ..materials.kernels import constitutive_kernel
from ..memory import free_bytes, reachable_arrays
from ..neighbors import NeighborList
from ..sph.kernel_function import kernel_normalisation, kernel_value
from ..sph.momentum import momentum_kernel
from ..sph.params import sph_params_type
from ..sph.rates import midstep_kernel, rates_kernel
from ..state import Model, State
from ..types import mat_type, vec_type
from ..water.forces import Water, up_axis
from .launcher import LaunchPlan

__all__ = ["NeighborTableTooLarge", "Solver", "SolverOptions", "neighbor_capacity", "stable_time_step",
           "step_kernels"]


class NeighborTableTooLarge(MemoryError):
    """The neighbour table of ``search = "list"`` would not fit in the device's free memory."""

    def __init__(self, particles: int, width: int, table_bytes: int, free: int, device: str):
        self.particles, self.width, self.table_bytes, self.free, self.device = particles, width, table_bytes, free, device
        super().__init__(f"the neighbour table of {particles} particles x {width} entries takes "
                         f"{table_bytes / 1e9:.3g} GB, and {device} has {free / 1e9:.3g} GB free")


#: the share of the free memory the neighbour table may take (the rest of a run needs about as much again)
TABLE_SHARE = 0.5


@dataclass(frozen=True, kw_only=True)
class SolverOptions:
    """Numerical options of the SPH solid solver (defaults: the reference paper's values).

    cfl: Courant number on the P-wave speed [-]; visc_alpha, visc_beta: Monaghan artificial viscosity [-];
    stress_eps, stress_n: artificial stress epsilon and exponent n (paper: 0.3, 4; default 0: it feeds
    energy into a loaded solid, see docs/design.md); xsph_eps: XSPH
    epsilon-bar (paper: 0.1); velocity_gradient: "sph" (the SPH gradient, kernel-corrected when
    kernel_correction is on: with the corrected Eq. 6 it forms the variationally consistent pair) or "sfdi"
    (paper Eq. 8); gravity [m/s^2];
    max_neighbors: capacity of each particle's neighbour list (None: from the model, :func:`neighbor_capacity`);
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
    visc_alpha: float = 1.0
    visc_beta: float = 1.0
    stress_eps: float = 0.0
    stress_n: int = 4
    xsph_eps: float = 0.1
    velocity_gradient: str = "sph"
    gravity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    max_neighbors: int | None = None
    kernel_correction: bool = True
    neighbor_skin: float = 0.2
    water: Water | None = None
    hourglass: float = 0.0
    contact_normal: str = "body"
    neighbor_search: str = "list"


def stable_time_step(model: Model, cfl: float, max_speed: float = 0.0) -> float:
    """dt = cfl * h / (c_p + |v|_max), with c_p the P-wave speed of the material [s]."""
    return cfl * model.smoothing_length / (model.material.p_wave_speed + max_speed)


def _default_max_neighbors(dim: int, h_over_dx: float) -> int:
    # lattice count inside the support 2h, times a margin for compression and clumping
    r = 2.0 * h_over_dx
    ideal = math.pi * r * r if dim == 2 else 4.0 / 3.0 * math.pi * r**3
    return int(math.ceil(1.6 * ideal / 8.0) * 8)


#: capacity of the neighbour lists over the most neighbours a particle has at the start: room for the
#: compression and the contacts a run brings (ice compresses by well under 1%; pieces that meet stay at about
#: the lattice's density); an overflow stops the run and says so (:meth:`Solver.check`)
NEIGHBOR_MARGIN = 1.3


def neighbor_capacity(model: Model, options: SolverOptions) -> int:
    """Entries per particle of the neighbour table: ``options.max_neighbors`` if given, else the most
    neighbours any particle of the model has at its reference positions times :data:`NEIGHBOR_MARGIN`,
    rounded up to a multiple of 8, and at most the lattice estimate with its margin of 1.6 (the table is
    the largest array of a run: 56% of its memory in 3D with the lattice estimate)."""
    if options.max_neighbors:
        return options.max_neighbors
    h = model.smoothing_length
    skin = options.neighbor_skin * h
    cap = _default_max_neighbors(model.dim, (2.0 * h + skin) / (2.0 * model.spacing))
    peak = NeighborList.peak_count(model.particle_x0, model.dim, model.scalar, 2.0 * h, skin)
    return min(cap, int(math.ceil(NEIGHBOR_MARGIN * max(peak, 1) / 8.0) * 8))


def step_kernels(dim: int, F, options: SolverOptions, material, *, friction_on: bool) -> dict:
    """The kernels a step of a model with ``dim``, scalar ``F``, ``options`` and ``material`` launches (the
    neighbour list's come from :mod:`icesph.neighbors`), by name: the one place that picks the
    specialisations, so that :class:`Solver` and the ahead-of-time CUDA build (tests/test_cuda_build.py)
    agree. ``friction_on``: whether some body has Coulomb friction (compiled in only then: frictionless
    models pay nothing for it)."""
    artificial = options.stress_eps > 0.0
    search = options.neighbor_search
    return {
        "midstep": midstep_kernel(F),
        "rates": rates_kernel(dim, F, options.velocity_gradient, options.kernel_correction, artificial, search),
        "constitutive": constitutive_kernel(dim, F, material.device(F), options.kernel_correction),
        "dummy_stress": dummy_stress_kernel(dim, F, search),
        "momentum": momentum_kernel(dim, F, options.kernel_correction, options.hourglass > 0.0, artificial, friction_on,
                                    search),
        "body_motion": body_motion_kernel(F),
        "body_impulse": body_impulse_kernel(dim, F, options.kernel_correction, artificial, friction_on, search),
    }


class Solver:
    """Advance a :class:`~icesph.state.State` of ``model`` by fixed steps of ``dt``."""

    def __init__(self, model: Model, options: SolverOptions, dt: float):
        self.model = model
        self.options = options
        self.dt = dt
        F = model.scalar
        self.F = F
        dev = model.device
        n = model.particle_count
        h = model.smoothing_length
        mat = model.material
        self._material_device = mat.device(F)
        self._material_params = mat.device_params(F)

        self.params = self._build_params(dt)
        self.speed_limit = F(mat.p_wave_speed)

        skin = options.neighbor_skin * h
        listed = options.neighbor_search == "list"
        max_nbr = neighbor_capacity(model, options) if listed else 0
        if listed:  # say so before allocating, rather than fail inside an allocation
            free = free_bytes(dev)
            table = 4 * n * max_nbr
            if free is not None and table > TABLE_SHARE * free:
                raise NeighborTableTooLarge(n, max_nbr, table, free, str(dev))
        self.neighbors = NeighborList(n, model.dim, F, 2.0 * h, max_nbr, dev, skin=skin,
                                      search=options.neighbor_search)
        self.grad_v = wp.zeros(n, dtype=mat_type(F), device=dev)
        #: mid-step positions x^n + dt/2 v^{n+1/2}, formed at the start of each step (:mod:`icesph.sph.rates`)
        self.x_mid = wp.zeros(n, dtype=vec_type(F), device=dev)
        # arrays of a feature that is off hold one element: the kernels compile their reads out (wp.static) or
        # skip them on the run's switch (p.stress_eps, p.hourglass), so only their argument slots remain
        artificial, hourglass = options.stress_eps > 0.0, options.hourglass > 0.0
        friction_on = any(b.friction > 0.0 for b in model.bodies)
        self.art_stress = wp.zeros(n if artificial else 1, dtype=mat_type(F), device=dev)
        #: S = sigma B / rho^2 of every particle at the last force evaluation (:mod:`icesph.sph.pair`)
        self.stress_term = wp.zeros(n, dtype=mat_type(F), device=dev)
        #: the hourglass control's accumulated Laplacian of the unpredicted displacement [1/m] and each
        #: particle's shear stiffness [Pa]
        self.hourglass = wp.zeros(max(1, model.solid_count) if hourglass else 1, dtype=vec_type(F), device=dev)
        self.shear_stiffness = wp.zeros(n if hourglass else 1, dtype=F, device=dev)
        self.shear_stiffness_near = wp.zeros(n if hourglass else 1, dtype=F, device=dev)
        #: unit direction into the ice at a free surface of it, zero inside (rates pass)
        self.surface_dir = wp.zeros(max(1, model.solid_count), dtype=vec_type(F), device=dev)
        #: -s_i u_t/|u_t| of each ice particle touching a body with Coulomb friction (:mod:`icesph.sph.momentum`)
        self.friction = wp.zeros(max(1, model.solid_count) if friction_on else 1, dtype=vec_type(F), device=dev)
        self.unstable = wp.zeros(1, dtype=wp.int32, device=dev)
        #: 1 where an ice particle's top face, when it is the top of the ice, stays dry below the water level
        #: (:mod:`icesph.water.forces`); set by :meth:`set_dry_top`
        self.dry_top = wp.zeros(max(1, model.solid_count), dtype=wp.int32, device=dev)
        if options.water is not None and options.water.dry_top:
            self.dry_top.fill_(1)
        self._scratch_step = wp.zeros(1, dtype=wp.int32, device=dev)

        k = step_kernels(model.dim, F, options, mat, friction_on=friction_on)
        self._midstep = k["midstep"]
        self._rates = k["rates"]
        self._constitutive = k["constitutive"]
        self._dummy = k["dummy_stress"]
        self._momentum = k["momentum"]
        self._body_motion = k["body_motion"]
        self._body_impulse = k["body_impulse"]
        #: impulse of the ice on each body particle since the last reset [N s] (per metre in 2D)
        self.body_impulse = wp.zeros(max(1, n - model.solid_count), dtype=vec_type(F), device=dev)
        self._graphs: dict = {}
        self._plans: dict = {}
        self._plan_states: list = []

    def _build_params(self, dt: float):
        F, model, options, mat = self.F, self.model, self.options, self.model.material
        h = model.smoothing_length
        p = sph_params_type(F)()
        p.h = F(h)
        p.inv_h = F(1.0 / h)
        p.kernel_norm = F(kernel_normalisation(model.dim, h))
        p.support_sq = F(4.0 * h * h)
        p.inv_w_dx = F(1.0 / kernel_value(model.dim, model.spacing, h))
        p.visc_alpha = F(options.visc_alpha)
        p.visc_beta = F(options.visc_beta)
        p.sound_speed = F(mat.bulk_sound_speed)
        p.stress_eps = F(options.stress_eps)
        p.stress_n = options.stress_n
        p.xsph_eps = F(options.xsph_eps)
        p.hourglass = F(options.hourglass)
        p.ice_normal = 1 if options.contact_normal == "ice" else 0
        p.dt = F(dt)
        p.gravity = vec_type(F)(*[F(g) for g in options.gravity])
        p.load_t_start = F(model.load_window[0])
        p.load_t_end = F(model.load_window[1])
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
        return p

    # -- the pieces of a step -------------------------------------------------------------------------
    def _plan_kinematics(self, plan: LaunchPlan, s_in: State, s_out: State, params) -> None:
        """Velocity gradient, density and positions at the new step, then the constitutive update."""
        m, nb = self.model, self.neighbors
        plan.add(
            self._body_motion, len(m.bodies),
            [s_in.step, params.dt, m.body_motion_start, m.body_motion_time, m.body_motion_velocity],
            [m.body_velocity],
        )
        plan.add(
            self._midstep, m.particle_count,
            [s_in.particle_x, s_in.particle_v, s_in.particle_a, m.particle_body, m.body_velocity, m.solid_count,
             params],
            [self.x_mid],
            offset=0,
        )
        plan.add(
            self._rates, m.particle_count,
            [s_in.particle_x, self.x_mid, s_in.particle_v, s_in.particle_a, s_in.particle_rho, m.particle_mass,
             m.particle_body, m.body_velocity, m.particle_normal, self.stress_term, self.art_stress, self.shear_stiffness, nb.access,
             m.solid_count, m.strained_count, params],
            # the correction matrices go where the constitutive pass puts S (icesph.sph.rates)
            [s_out.particle_x, s_out.particle_v, s_out.particle_rho, self.grad_v, self.stress_term,
             self.shear_stiffness_near, self.surface_dir],
            offset=0,
        )
        plan.add(
            self._constitutive, m.strained_count,
            [s_in.particle_stress, s_in.particle_eps_p, self.grad_v, s_out.particle_rho, self.stress_term, params,
             self._material_params],
            [s_out.particle_stress, s_out.particle_eps_p, self.art_stress, self.shear_stiffness, self.stress_term],
            offset=0,
        )

    def _plan_forces(self, plan: LaunchPlan, s_in: State, s_out: State, kick: float, step_out: wp.array,
                     params) -> None:
        """Neighbours, dummy stresses and accelerations at ``s_out``'s positions and stresses."""
        m, nb = self.model, self.neighbors
        nb.add_to_plan(plan, s_out.particle_x)
        plan.add(
            self._dummy, m.dummy_count,
            [s_out.particle_x, s_out.particle_rho, nb.access, m.solid_count, self.params],
            [s_out.particle_stress, self.art_stress, self.stress_term],
            offset=m.strained_count,
        )
        plan.add(
            self._momentum, m.solid_count,
            [s_out.particle_x, s_in.particle_v, s_in.particle_a, s_out.particle_rho, self.stress_term,
             self.art_stress, m.particle_mass, self.dry_top, m.particle_load, m.particle_normal, nb.access, s_in.step,
             self.grad_v, self.shear_stiffness_near, m.particle_x0, self.x_mid, self.surface_dir, m.particle_body,
             m.body_velocity, m.body_friction, m.solid_count, m.strained_count, self.F(kick), self.speed_limit,
             self.params],
            [s_out.particle_v, s_out.particle_a, step_out, self.unstable, self.hourglass, self.friction],
            offset=0,
        )
        plan.add(
            self._body_impulse, m.particle_count - m.solid_count,
            [s_out.particle_x, self.stress_term, self.art_stress,
             m.particle_mass, m.particle_normal, self.surface_dir, self.friction, m.particle_body, m.body_friction,
             nb.access, m.solid_count, params],
            [self.body_impulse],
            offset=m.solid_count,
        )

    def set_dry_top(self, mask) -> None:
        """Which ice particles keep a dry top face (bool (solid_count,)); e.g. the intact sheet but not the
        broken pieces, which the water floods. Without water or with ``water.dry_top`` off: ignored."""
        if self.options.water is None or not self.options.water.dry_top:
            return
        self.dry_top.assign(np.asarray(mask, dtype=np.int32))

    def prime(self, state: State, scratch: State) -> State:
        """Prepare a fresh state for stepping: neighbour list, correction matrices, dummy stresses,
        artificial stress and a^0. Returns the primed state (``scratch``, a copy of ``state`` plus these)."""
        scratch.copy_from(state)
        self.neighbors.build(state.particle_x)
        plan = LaunchPlan(self.model.device)
        still = self._build_params(0.0)
        self._plan_kinematics(plan, state, scratch, still)
        self._plan_forces(plan, state, scratch, 0.0, self._scratch_step, still)
        plan.run()
        return scratch

    def _step_plan(self, s_in: State, s_out: State) -> LaunchPlan:
        key = (id(s_in), id(s_out))
        plan = self._plans.get(key)
        if plan is None:
            plan = LaunchPlan(self.model.device)
            self._plan_kinematics(plan, s_in, s_out, self.params)
            self._plan_forces(plan, s_in, s_out, 0.5 * self.dt, s_out.step, self.params)
            plan.compile()  # CPU: record as CPU graphs (no-op on CUDA, which captures below)
            self._plans[key] = plan
            self._plan_states.extend((s_in, s_out))  # keep the arrays a plan refers to alive
        return plan

    def step(self, s_in: State, s_out: State) -> None:
        """Advance ``s_in`` by one step into ``s_out`` (the caller swaps them)."""
        graph = self._graphs.get((id(s_in), id(s_out)))
        if graph is not None:
            wp.capture_launch(graph)
            return
        self._step_plan(s_in, s_out).run()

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
                plan = self._step_plan(s_in, s_out)
                plan.run()  # warm up: first-use allocations (e.g. the radix sort's scratch) happen outside
                with wp.ScopedCapture(device=self.model.device) as cap:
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
