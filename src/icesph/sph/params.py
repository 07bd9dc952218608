"""The per-run constant block that every SPH kernel of a step receives (one struct, filled once)."""

import functools

import warp as wp

from ..types import vec_type

__all__ = ["sph_params_type"]


@functools.cache
def sph_params_type(F):
    V = vec_type(F)

    @wp.struct
    class SPHParams:
        """Constants of one run. Units SI.

        h: smoothing length [m]; inv_h = 1/h; kernel_norm: sigma_d of the cubic spline [1/m^dim];
        support_sq: (2h)^2 [m^2]; inv_w_dx: 1 / W(dx, h) for the artificial stress f_ij [m^dim];
        visc_alpha, visc_beta: Monaghan artificial viscosity coefficients [-]; sound_speed: c0 = sqrt(K/rho0)
        used by the viscosity [m/s]; stress_eps, stress_n: artificial stress epsilon and exponent n [-];
        xsph_eps: XSPH epsilon-bar [-]; hourglass: the hourglass control's coefficient zeta [-] (0: off);
        ice_normal (0/1): frictionless contact along the ice's normal; dt: time step [s]; gravity [m/s^2]; load_t_start, load_t_end:
        the window in which external loads act [s]; water_on (0/1), water_level [m], water_density
        [kg/m^3], up (unit vector against gravity), g_mag [m/s^2], cell (the particle size dx) [m],
        drag_linear [1/s], drag_quadratic [1/m], current [m/s]: the water of :mod:`icesph.water`; dry_area:
        the top face of a particle, dx^(dim-1) [m^(dim-1)].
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

    return SPHParams
