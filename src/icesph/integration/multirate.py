r"""Steps of two lengths: the ice's steps inside one of the water's (multi-rate time stepping).

The ice's step is set by its P-wave speed, the water's by its (artificial) sound speed: in the shipped wet
cases the ice's is five to seven times shorter. With one step for both, every water particle, the larger
and the dearer phase, pays for the ice's stiffness. With ``[water] ice_substeps``, one step of the solver
is the water's, :math:`\Delta t`, and the ice takes :math:`k` steps of :math:`\delta t = \Delta t/k`
within it, as SPHinXsys couples a fluid to a stiffer solid (Zhang, Rezavand & Hu 2021):

* the ice's steps between the water's take the water's force on each ice particle as it was at the
  water's last step, held (``work.water_force``); they neither read nor move the water, whose velocity,
  acceleration and density each of them carries over unchanged;
* the last of the :math:`k` is a whole step: the ice's step as before, then the water's velocity-Verlet
  step of :math:`\Delta t`, which sees each ice and body particle half-way between where it was at the
  water's step's start (``work.x_macro``) and where the ice's steps have taken it, moving at its mean
  velocity over the step; the water's force on the ice is taken afresh at the new positions, where the
  water's own momentum pass takes the opposite.

Over a run both sides receive the same impulse of each pair force (the ice :math:`\delta t` per step for
:math:`k` steps, the water :math:`\Delta t` split over the two half-kicks of its step), one step apart, so
momentum is exchanged equally and oppositely up to one water step's term. The water's load on a body is
integrated once per water step, over :math:`\Delta t`.
"""


import functools
import math

import warp as wp

from ..state import fields_struct
from ..sph.work import work_struct

__all__ = ["time_steps", "water_carry_kernel", "macro_start_kernel"]


def time_steps(model, cfl: float, max_speed: float = 0.0, water_cfl: float = 0.25,
               ice_substeps: int | str = 1) -> tuple[float, int]:
    """(dt, k): the solver's step [s] and the ice's steps within it. The ice's stable step is cfl * h /
    (c_p + |v|_max) and the water's water_cfl * h_w / (c_0 + |v|_max). With ``ice_substeps`` 1, or without
    both phases, k = 1 and dt the smaller of the two; with an integer k > 1, dt = the smaller of the water's
    and k times the ice's; with "auto", k is the fewest ice steps that fit into the water's (1 where the
    water's is the shorter) and dt the water's."""
    ice = water = math.inf
    if model.solid_count and model.material is not None:
        ice = cfl * model.smoothing_length / (model.material.p_wave_speed + max_speed)
    if model.water is not None:
        water = water_cfl * model.water.smoothing_length / (model.water.material.sound_speed + max_speed)
    if ice_substeps == 1 or not (math.isfinite(ice) and math.isfinite(water)):
        return min(ice, water), 1
    k = max(1, math.ceil(water / ice - 1e-9)) if ice_substeps == "auto" else int(ice_substeps)
    if k == 1:
        return min(ice, water), 1
    return min(water, k * ice), k


@functools.cache
def water_carry_kernel(F):
    """An ice step between the water's: each water particle's velocity, acceleration and density carried
    from the step's start into its end state (the positions are one array for both states)."""
    FL = fields_struct(F)

    @wp.kernel(module="unique", enable_backward=False)
    def water_carry(tid_offset: int, s: FL, out: FL):
        i = wp.tid() + tid_offset
        out.v[i] = s.v[i]
        out.a[i] = s.a[i]
        out.rho[i] = s.rho[i]

    return water_carry


@functools.cache
def macro_start_kernel(F):
    """The first ice step of a water step: where each ice and body particle is at the water step's start."""
    FL, WK = fields_struct(F), work_struct(F)

    @wp.kernel(module="unique", enable_backward=False)
    def macro_start(tid_offset: int, s: FL, w: WK):
        i = wp.tid() + tid_offset
        w.x_macro[i] = s.x[i]

    return macro_start
