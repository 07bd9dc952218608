"""The typed case configuration. Units are SI; every default is documented here, in one place.

The ``setup`` table chooses the case geometry by its ``kind``; each shipped case registers its own setup
model (see :mod:`icesph.cases`), so its keys are validated as strictly as the common ones.
"""

from __future__ import annotations

import functools
from typing import Annotated, Literal, Union

from pydantic import Field, model_validator

from ..cases.registry import setup_models
from .base import Strict

__all__ = ["case_config_model", "Case", "Material", "Numerics", "Time", "Physics"]


class Case(Strict):
    name: str = Field(min_length=1, description="case name, used for the default output folder")
    description: str = ""
    dimension: Literal[2, 3] = Field(description="2 (plane strain, per metre of depth) or 3")


class Material(Strict):
    model: Literal["elastic"] = "elastic"
    density: float = Field(gt=0, description="reference density rho0 [kg/m^3]")
    youngs_modulus: float = Field(gt=0, description="Young's modulus E [Pa]")
    poisson_ratio: float = Field(gt=-1.0, lt=0.5, description="Poisson's ratio nu [-], in (-1, 0.5)")


class Numerics(Strict):
    spacing: float = Field(gt=0, description="initial particle spacing dx [m]")
    h_over_dx: float = Field(1.3, ge=0.8, le=3.0, description="smoothing length over spacing [-]")
    cfl: float = Field(0.3, gt=0, le=1.0, description="Courant number on the P-wave speed [-]")
    precision: Literal["float64", "float32"] = "float64"
    velocity_gradient: Literal["sfdi", "sph"] = Field(
        "sph", description="SPH gradient (kernel-corrected when kernel_correction) or SFDI (paper Eq. 8)"
    )
    kernel_correction: bool = Field(
        True, description="first-order kernel-gradient correction of Eq. 6 (false: the paper's plain Eq. 6)"
    )
    viscosity_alpha: float = Field(1.0, ge=0, description="Monaghan artificial viscosity alpha [-]")
    viscosity_beta: float = Field(1.0, ge=0, description="Monaghan artificial viscosity beta [-]")
    artificial_stress_epsilon: float = Field(0.3, ge=0, le=1.0, description="artificial stress epsilon [-]")
    artificial_stress_exponent: int = Field(4, ge=1, le=12, description="artificial stress exponent n [-]")
    xsph_epsilon: float = Field(0.1, ge=0, le=1.0, description="XSPH epsilon-bar [-], paper Eq. 7")
    neighbor_skin: float = Field(0.2, ge=0, le=1.0, description="Verlet skin of the neighbour list, fraction of h [-]")


class Time(Strict):
    end_time: float = Field(ge=0, description="simulated time to reach [s]")
    output_interval: float = Field(gt=0, description="time between rows of timeseries.csv [s]")
    snapshot_interval: float = Field(gt=0, description="time between particle snapshots [s]")
    check_interval_steps: int = Field(50, ge=1, description="steps between instability checks [-]")


class Physics(Strict):
    gravity: list[float] = Field([0.0, 0.0, 0.0], min_length=3, max_length=3, description="gravity [m/s^2], (x, y, z)")


@functools.cache
def case_config_model():
    """The CaseConfig model: common tables plus the union of the shipped cases' setup tables."""
    models = setup_models()
    setup_type = Annotated[Union[tuple(models)], Field(discriminator="kind")] if len(models) > 1 else models[0]

    class CaseConfig(Strict):
        """A whole case file."""

        case: Case
        setup: setup_type
        material: Material
        numerics: Numerics
        time: Time
        physics: Physics = Physics()

        @model_validator(mode="after")
        def _intervals(self):
            if self.time.snapshot_interval < self.time.output_interval:
                raise ValueError(
                    f"time.snapshot_interval = {self.time.snapshot_interval!r}: expected >= "
                    f"time.output_interval ({self.time.output_interval!r})"
                )
            return self

    return CaseConfig

