"""Scalar, vector and tensor types shared by every kernel factory.

Positions and velocities are ``vec3`` and stresses and velocity gradients ``mat33`` in 2D as well as in
3D: in 2D (plane strain) the z components of position and velocity stay zero, the z row and column of the
velocity gradient are zero, but ``sigma_zz`` is a real, evolving stress.
"""

import functools

import numpy as np
import warp as wp

__all__ = ["DeviceFunctions", "PRECISIONS", "scalar_type", "vec_type", "mat_type", "numpy_dtype"]

PRECISIONS = ("float32", "float64")


def scalar_type(precision: str):
    """The Warp scalar type for a precision name (``"float32"`` or ``"float64"``)."""
    if precision == "float64":
        return wp.float64
    if precision == "float32":
        return wp.float32
    raise ValueError(f"precision must be one of {PRECISIONS}, got {precision!r}")


@functools.cache
def vec_type(F):
    return wp.types.vector(3, F)


@functools.cache
def mat_type(F):
    return wp.types.matrix((3, 3), F)


def numpy_dtype(F):
    return np.float64 if F == wp.float64 else np.float32


class DeviceFunctions:
    """A named bundle of Warp device functions and structs, hashable by identity (factories cache them)."""

    def __init__(self, **members):
        self.__dict__.update(members)
