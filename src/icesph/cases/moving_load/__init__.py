r"""A line load moving at a steady speed over a floating ice sheet, water as particles: the ice-road problem
(Davys, Hosking & Sneyd 1985; Squire et al. 1996), issue 28's check that the water makes the ice's response
depend on speed the way water does.

This package is the case's ``[setup]`` table (:class:`Setup`), which validating a case file reads without the
solver; the build, the check and the figure are :mod:`icesph.cases.moving_load.case`.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from ...strict import Strict

__all__ = ["Setup"]


class Setup(Strict):
    kind: Literal["moving-load"]
    length: float = Field(gt=1.0e-4, le=1.0e4, description="sheet length L [m], centred on x = 0")
    thickness: float = Field(gt=1.0e-4, le=1.0e4, description="sheet thickness h [m]")
    line_load: float = Field(gt=0, le=1.0e9, description="downward line load P [N/m]")
    load_width: float = Field(gt=0, le=1.0e4, description="width 2a of the strip that carries the load [m]")
    load_speed: float = Field(ge=0, le=1.0e3, description="the strip's speed along +x once it has accelerated [m/s]: "
                              "below the minimum phase speed c_min of flexural-gravity waves (the steady response "
                              "exists only there)")
    load_start_x: float = Field(ge=-1.0e4, le=1.0e4, description="the strip's centre while it stands [m]")
    load_start: float = Field(ge=0, le=1.0e4, description="the load comes on at this time [s], at rest")
    load_ramp: float = Field(ge=0, le=1.0e4, description="the load rises linearly from zero over this time [s]")
    move_start: float = Field(ge=0, le=1.0e4, description="the strip starts to move at this time [s]: until then "
                              "the sheet settles under it at rest (water.settling_time, at most this)")
    accel_time: float = Field(ge=0, le=1.0e4, description="the strip's speed rises linearly from zero to load_speed "
                              "over this time [s]")
    measure_time: float = Field(gt=0, le=1.0e4, description="the deflection at rest is the mean over this time "
                                "before move_start, the steady one over the run's last this [s]")
