r"""Prescribed rigid-body motion, evaluated on the device at the start of every step.

Each body has a velocity history: a table of times and velocities, interpolated linearly and held constant
before the first and after the last entry (a constant velocity is a one-row table). The kernel writes
:math:`v_b(t^{n+1/2})`, the velocity at the middle of the step, which moves the body's particles over the
step (exact for a piecewise-linear history sampled inside one segment) and is what the ice sees. Reading
the time from the device step counter keeps the step free of host copies (CUDA-graph capturable).
"""

import functools

import warp as wp

from ..types import vec_type

__all__ = ["body_motion_kernel"]


@functools.cache
def body_motion_kernel(F):
    V = vec_type(F)

    @wp.kernel(module="unique", enable_backward=False)
    def body_motion(
        step: wp.array(dtype=wp.int32),
        dt: F,
        start: wp.array(dtype=wp.int32),
        table_t: wp.array(dtype=F),
        table_v: wp.array(dtype=V),
        # outputs
        body_velocity: wp.array(dtype=V),
    ):
        b = wp.tid()
        t = (F(step[0]) + F(0.5)) * dt
        k0 = start[b]
        k1 = start[b + 1] - 1
        v = table_v[k0]
        if t >= table_t[k1]:
            v = table_v[k1]
        elif t > table_t[k0]:
            for k in range(k0, k1):
                if t >= table_t[k] and t < table_t[k + 1]:
                    w = (t - table_t[k]) / (table_t[k + 1] - table_t[k])
                    v = table_v[k] + w * (table_v[k + 1] - table_v[k])
        body_velocity[b] = v

    return body_motion
