"""What the kernels of a run are built with: compile-time features and the per-run constant block.

:class:`Features` is the one record of a run's compile-time switches: each kernel factory takes it and
compiles a feature's code in (``wp.static``) only where it is on, so a run without hourglass control,
artificial stress, friction or water reads none of their arrays (they are left unallocated, not padded with
placeholder elements). :func:`sph_params_type` is the struct of run constants (filled once) that every SPH
kernel of a step receives.
"""

import functools
from dataclasses import dataclass

import warp as wp

from ..types import vec_type

__all__ = ["Features", "sph_params_type", "WATER_MODELS"]

#: the values of ``water.model``: the water's buoyancy on the ice only (paper Eq. 11), or water as particles
WATER_MODELS = ("buoyancy", "particles")


@dataclass(frozen=True, kw_only=True)
class Features:
    """The compile-time switches of a run's kernels (hashable: the factories cache on it).

    dim: 2 or 3; F: the Warp scalar type; gradient: "sph" or "sfdi" (the ice's velocity gradient);
    kernel_correction: the ice's kernel-gradient correction; artificial: the artificial stress;
    hourglass: the hourglass control; friction: some body has Coulomb friction; buoyancy: the water
    model of Eq. 11 (buoyancy, dry top, drag on the ice); water: water particles (a phase of its own);
    multires: water particles at another spacing than the ice's (pair cut-offs by the pair of phases);
    loads: the case has external loads on the ice; search: the neighbour search ("list" or "cells");
    water_kernel: the kernel of every pair with a water particle in it (:data:`icesph.sph.kernel_function.KERNELS`);
    water_diffusion: the density diffusion's form (:data:`icesph.materials.fluid.DIFFUSION_FORMS`);
    water_ghosts: the ice's top face continues upwards as columns of ghost ice for the water's kernel, which
    reaches past a thin sheet where the water is coarser than the ice (:mod:`icesph.sph.fluid`, the far face);
    substep: the ice takes several steps within one of the water's (:mod:`icesph.integration.solver`): the
    water's load on the ice is held between the water's steps, and the water sees the ice's mean motion over
    its step.
    """

    dim: int
    F: type
    gradient: str = "sph"
    kernel_correction: bool = True
    artificial: bool = False
    hourglass: bool = False
    friction: bool = False
    buoyancy: bool = False
    water: bool = False
    multires: bool = False
    loads: bool = False
    search: str = "list"
    water_kernel: str = "cubic-spline"
    water_diffusion: str = "fourtakas"
    water_ghosts: bool = False
    substep: bool = False


@functools.cache
def sph_params_type(F):
    V = vec_type(F)

    @wp.struct
    class SPHParams:
        """Constants of one run. Units SI.

        The ice (and the bodies' contact with it): h: smoothing length [m]; inv_h = 1/h; kernel_norm:
        sigma_d of the cubic spline [1/m^dim]; support_sq: (2h)^2 [m^2]; inv_w_dx: 1 / W(dx, h) for the
        artificial stress f_ij [m^dim]; visc_alpha, visc_beta: Monaghan artificial viscosity coefficients
        [-]; sound_speed: c0 = sqrt(K/rho0) used by the viscosity [m/s]; stress_eps, stress_n: artificial
        stress epsilon and exponent n [-]; xsph_eps: XSPH epsilon-bar [-]; hourglass: the hourglass
        control's coefficient zeta [-]; ice_normal (0/1): frictionless contact along the ice's normal;
        dt: time step [s]; gravity [m/s^2]; load_t_start, load_t_end: the window in which external loads
        act [s]; load_ramp: they rise linearly from zero over this time from load_t_start [s] (0: at once);
        load_x0, load_speed, load_half_width, load_move_start, load_accel_time: a load moving along x, over cells
        of width ``cell`` (:class:`icesph.state.Model`'s ``load_motion``; load_half_width 0: the loads stay put).

        The buoyancy model (:mod:`icesph.water.buoyancy`): water_on (0/1), water_level [m], water_density
        [kg/m^3], up (unit vector against gravity), g_mag [m/s^2], cell (the particle size dx) [m],
        drag_linear [1/s], drag_quadratic [1/m], current [m/s]; dry_area: the top face of a particle,
        dx^(dim-1) [m^(dim-1)].

        Water particles (:mod:`icesph.sph.fluid`; every pair with a water particle in it): w_inv_h,
        w_kernel_norm, w_support_sq: the pair kernel's 1/h, sigma_d and (2h)^2 with the water's h (the
        larger of the two phases' where they differ); w_h [m]; w_rho0: the equation of state's reference
        density [kg/m^3]; w_c0: its sound speed [m/s]; w_c0_sq = c0^2; w_alpha: the water's artificial
        viscosity [-]; w_delta: the density diffusion's delta [-]; w_speed_limit: a water particle faster
        than this has gone unstable [m/s]; w_ice_core_radius, w_core_radius [m], w_core_force [N, per metre
        in 2D]: the water-ice and water-body pairs' core repulsion (:func:`icesph.sph.fluid.interface_core`); w_up: the
        unit vector against gravity (zero without gravity), which the far face's columns rise along
        (:func:`icesph.sph.fluid.ghost_column_func`); damp_x_lo, damp_x_hi: the inner edges of the damping zones at
        the tank's two ends along x [m]; damp_length: their length [m] (0: none); damp_rate: the
        relaxation rate at the outer edge [1/s]; settle_rate: every water particle's relaxation rate [1/s]
        while the time is below settle_end [s].

        Steps of two lengths (``Features.substep``): step_dt: the time one count of the step counter stands
        for, the ice's step [s] (dt itself where every phase takes one step); water_dt: the water's step [s],
        which its load on the bodies is integrated over; water_pairs (0/1): whether this pass takes the water's
        pairs (0: the ice's steps between the water's, which use the water's load held from its last step);
        w_inv_dt: 1 / the water's step (0 where the step is 0: the priming evaluation) [1/s].
        """

        h: F
        inv_h: F
        kernel_norm: F
        support_sq: F
        inv_w_dx: F
        visc_alpha: F
        visc_beta: F
        sound_speed: F
        stress_eps: F
        stress_n: wp.int32
        xsph_eps: F
        hourglass: F
        ice_normal: wp.int32
        dt: F
        gravity: V
        load_t_start: F
        load_t_end: F
        load_ramp: F
        load_x0: F
        load_speed: F
        load_half_width: F
        load_move_start: F
        load_accel_time: F
        water_on: wp.int32
        water_level: F
        water_density: F
        up: V
        g_mag: F
        cell: F
        dry_area: F
        drag_linear: F
        drag_quadratic: F
        current: V
        w_inv_h: F
        w_kernel_norm: F
        w_support_sq: F
        w_h: F
        w_rho0: F
        w_c0: F
        w_c0_sq: F
        w_alpha: F
        w_delta: F
        w_speed_limit: F
        w_ice_core_radius: F
        w_core_radius: F
        w_core_force: F
        w_up: V
        damp_x_lo: F
        damp_x_hi: F
        damp_length: F
        damp_rate: F
        settle_rate: F
        settle_end: F
        step_dt: F
        water_dt: F
        water_pairs: wp.int32
        w_inv_dt: F

    return SPHParams
