r"""External loads on the ice: how far a moving load has travelled (:meth:`icesph.builder.ModelBuilder.add_moving_load`).

A load that starts to move at :math:`t_m` and whose speed rises linearly to U over :math:`T_a` has travelled

.. math:: s(\tau) = U\,\frac{\tau^2}{2 T_a} \;(0 \le \tau < T_a), \qquad U\,(\tau - T_a/2) \;(\tau \ge T_a),
          \qquad \tau = t - t_m,

and none before :math:`t_m`; :math:`T_a = 0` starts it at U at once. The momentum pass
(:mod:`icesph.sph.momentum`) and the cases' measurements (on the host) take the same travel.
"""

import functools

import numpy as np
import warp as wp

__all__ = ["load_travel", "load_travel_func"]


def load_travel(tau, accel_time: float):
    """s(tau) / U [m per m/s] (module text), for tau = t - t_m [s] (an array or a float)."""
    tau = np.maximum(np.asarray(tau, dtype=float), 0.0)
    if accel_time <= 0.0:
        return tau
    return np.where(tau < accel_time, 0.5 * tau * tau / accel_time, tau - 0.5 * accel_time)


@functools.cache
def load_travel_func(F):
    """The device function ``load_travel(tau, accel_time) -> s / U`` of :func:`load_travel`."""

    @wp.func
    def travel(tau: F, accel_time: F) -> F:
        if tau <= F(0.0):
            return F(0.0)
        if tau < accel_time:
            return F(0.5) * tau * tau / accel_time
        return tau - F(0.5) * accel_time

    return travel
