"""The solver's per-particle work arrays, bundled into one Warp struct that every kernel of a step receives.

An array of a feature that is off is left unset (null): the kernels compile their reads out
(:class:`icesph.sph.params.Features`), so a switched-off feature costs neither memory nor an argument
slot, and a read that should not happen fails loudly instead of reading a placeholder. (No postponed
annotations here: Warp reads the struct's field types from them.)
"""

import functools

import warp as wp

from ..types import mat_type, vec_type

__all__ = ["work_struct", "allocate_work", "CARRIED"]

#: the work arrays that one step leaves for the next, which a checkpoint must keep besides the State (the
#: others are rebuilt within a step before they are read)
CARRIED = ("art_stress", "stress_term", "shear_stiffness", "body_impulse", "dry_top", "hourglass", "surface_dir",
           "pressure", "water_impulse", "water_force", "ghost_cover")


@functools.cache
def work_struct(F):
    r"""Fields, each (n,) unless said (n: all particles; ``body_end``: all but the water):

    x_mid: mid-step positions :math:`x^n + \tfrac{\Delta t}{2} v^{n+1/2}` [m]; grad_v: velocity gradient
    [1/s] (body_end); stress_term: :math:`S = \sigma B/\rho^2` of the last force evaluation (body_end; the
    rates pass puts the correction matrices B there first, :mod:`icesph.sph.rates`); art_stress: the
    artificial stress R (body_end; artificial stress only); hourglass: the hourglass control's accumulated
    Laplacian [1/m] (ice); shear_stiffness, shear_stiffness_near: each particle's shear stiffness and the
    least among its neighbours [Pa] (body_end; hourglass only); surface_dir: the unit direction into the
    ice at its free surface (ice); friction: :math:`-s_i \hat u_t` of each ice particle touching a body with
    Coulomb friction (ice; friction only); dry_top: 1 where an ice particle's top face may stay dry (ice;
    buoyancy model only); body_impulse: the ice's impulse on each clamp and body particle since the last
    output [N s] (indices from ``solid_count``); unstable: 0, or 1 + a particle that blew up (1,).
    Water particles only: pressure: the water's pressure [Pa] (water, indices from ``body_end``);
    water_impulse: the water's impulse on each of them since the last output [N s]
    (body_end); water_speed: the largest water speed since the last output [m/s] (1,); density_gradient: the
    renormalised gradient of the water's density [kg/m^4] (water, from ``body_end``; the renormalised
    diffusion only); ghost_cover: how far a water particle lies under the top face of ice thinner than its
    kernel, 0 to 1 (water, from ``body_end``; the far face only: :func:`icesph.sph.fluid.ghost_column_func`;
    the water's density pass writes it, after reading the last step's). With the ice's steps inside the
    water's (``Features.substep``): water_force: the water's
    force on each ice particle at the water's last step, which the ice's steps between hold [N, per metre in
    2D] (ice); x_macro: the positions of the ice and the bodies at the start of the water's step [m] (body_end).
    """
    V, M = vec_type(F), mat_type(F)

    @wp.struct
    class Work:
        x_mid: wp.array(dtype=V)
        grad_v: wp.array(dtype=M)
        stress_term: wp.array(dtype=M)
        art_stress: wp.array(dtype=M)
        hourglass: wp.array(dtype=V)
        shear_stiffness: wp.array(dtype=F)
        shear_stiffness_near: wp.array(dtype=F)
        surface_dir: wp.array(dtype=V)
        friction: wp.array(dtype=V)
        dry_top: wp.array(dtype=wp.int32)
        body_impulse: wp.array(dtype=V)
        unstable: wp.array(dtype=wp.int32)
        pressure: wp.array(dtype=F)
        water_impulse: wp.array(dtype=V)
        water_speed: wp.array(dtype=F)
        density_gradient: wp.array(dtype=V)
        ghost_cover: wp.array(dtype=F)
        water_force: wp.array(dtype=V)
        x_macro: wp.array(dtype=V)

    return Work


def allocate_work(model, features) -> dict:
    """The work arrays of ``model`` for ``features`` (:class:`icesph.sph.params.Features`) by field name; a
    feature that is off gets none (the struct's field stays null)."""
    F, dev = model.scalar, model.device
    V, M = vec_type(F), mat_type(F)
    n, ns, nb = model.particle_count, model.solid_count, model.body_end

    def z(size, dtype):
        return wp.zeros(max(1, size), dtype=dtype, device=dev)

    out = {
        "x_mid": z(n, V), "grad_v": z(nb, M), "stress_term": z(nb, M), "surface_dir": z(ns, V),
        "body_impulse": z(nb - ns, V), "unstable": z(1, wp.int32),
    }
    if features.artificial:
        out["art_stress"] = z(nb, M)
    if features.hourglass:
        out["hourglass"] = z(ns, V)
        out["shear_stiffness"] = z(nb, F)
        out["shear_stiffness_near"] = z(nb, F)
    if features.friction:
        out["friction"] = z(ns, V)
    if features.buoyancy:
        out["dry_top"] = z(ns, wp.int32)
    if features.water:
        out["pressure"] = z(model.water_count, F)
        out["water_impulse"] = z(nb, V)
        out["water_speed"] = z(1, F)
        if features.water_diffusion == "renormalised":
            out["density_gradient"] = z(model.water_count, V)
        if features.water_ghosts:
            out["ghost_cover"] = z(model.water_count, F)
        if features.substep:
            out["water_force"] = z(ns, V)
            out["x_macro"] = z(nb, V)
    return out
