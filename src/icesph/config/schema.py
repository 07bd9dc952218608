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

__all__ = ["case_config_model", "Case", "Material", "ElasticMaterial", "DruckerPragerMaterial", "BodyConfig",
           "Numerics", "Time", "Physics", "MATERIAL_MODELS"]


class Case(Strict):
    name: str = Field(min_length=1, description="case name, used for the default output folder")
    description: str = ""
    dimension: Literal[2, 3] = Field(description="2 (plane strain, per metre of depth) or 3")


class ElasticMaterial(Strict):
    model: Literal["elastic"]
    density: float = Field(gt=0, le=1.0e5, description="reference density rho0 [kg/m^3]")
    youngs_modulus: float = Field(gt=0, le=1.0e13, description="Young's modulus E [Pa]")
    poisson_ratio: float = Field(gt=-1.0, lt=0.5, description="Poisson's ratio nu [-], in (-1, 0.5)")


class DruckerPragerMaterial(Strict):
    """Drucker-Prager ice with cohesion softening (paper Table 1; :mod:`icesph.materials.drucker_prager`)."""

    model: Literal["drucker-prager"]
    density: float = Field(gt=0, le=1.0e5, description="reference density rho0 [kg/m^3]")
    youngs_modulus: float = Field(gt=0, le=1.0e13, description="Young's modulus E [Pa]")
    poisson_ratio: float = Field(gt=-1.0, lt=0.5, description="Poisson's ratio nu [-], in (-1, 0.5)")
    cohesion: float = Field(gt=0, le=1.0e11, description="initial cohesion c0 [Pa]")
    friction_angle_deg: float = Field(gt=0, lt=90, description="friction angle phi [deg], in (0, 90)")
    dilatancy_angle_deg: float | None = Field(
        None, gt=0, description="dilatancy angle psi [deg], in (0, phi]; default phi / 3 (the paper's)"
    )
    softening_modulus: float = Field(0.0, ge=0, description="k in c = c0 - k eps_p [Pa]")
    residual_cohesion: float = Field(0.0, ge=0, description="c_R, the floor of the softened cohesion [Pa]")
    yield_matching: Literal["paper", "plane-strain"] = Field(
        "paper", description="cone constants: the paper's (Table 1) or Bui et al. (2008) plane strain"
    )

    @model_validator(mode="after")
    def _consistent(self):
        if self.dilatancy_angle_deg is not None and self.dilatancy_angle_deg > self.friction_angle_deg:
            raise ValueError(
                f"material.dilatancy_angle_deg = {self.dilatancy_angle_deg!r}: expected <= "
                f"material.friction_angle_deg ({self.friction_angle_deg!r})"
            )
        if self.residual_cohesion > self.cohesion:
            raise ValueError(
                f"material.residual_cohesion = {self.residual_cohesion!r}: expected <= material.cohesion "
                f"({self.cohesion!r})"
            )
        return self


Material = Annotated[Union[ElasticMaterial, DruckerPragerMaterial], Field(discriminator="model")]

#: the values of material.model
MATERIAL_MODELS = ("elastic", "drucker-prager")


class BoxShape(Strict):
    type: Literal["box"]
    lo: list[float] = Field(min_length=3, max_length=3, description="lower corner [m]")
    hi: list[float] = Field(min_length=3, max_length=3, description="upper corner [m]")


class DiscShape(Strict):
    type: Literal["disc"]
    center: list[float] = Field(min_length=3, max_length=3, description="centre [m]")
    radius: float = Field(gt=0, description="radius [m]")
    z_range: list[float] = Field([0.0, 0.0], min_length=2, max_length=2, description="3D: extent along z [m]")


class PolygonShape(Strict):
    type: Literal["polygon"]
    vertices: list[list[float]] = Field(min_length=3, description="vertices (x, y) in the xy plane [m]")
    z_range: list[float] = Field([0.0, 0.0], min_length=2, max_length=2, description="3D: extent along z [m]")


Shape = Annotated[Union[BoxShape, DiscShape, PolygonShape], Field(discriminator="type")]


class BodyConfig(Strict):
    """A rigid body or wall of dummy particles (``[[bodies]]``), moving with a prescribed velocity."""

    name: str = Field(min_length=1, pattern=r"^[A-Za-z][A-Za-z0-9_]*$", description="name, used in output columns")
    shape: Shape
    layers: int = Field(3, ge=1, le=16, description="particle layers below the surface [-]")
    contact: Literal["frictionless", "paper"] = Field(
        "frictionless", description="frictionless, unilateral contact (default) or the paper's plain Eq. 9 coupling"
    )
    velocity: list[float] = Field([0.0, 0.0, 0.0], min_length=3, max_length=3, description="velocity [m/s]")
    motion: list[list[float]] = Field(
        [], description="velocity history instead of velocity: rows [t, vx, vy, vz] [s, m/s], t increasing"
    )

    @model_validator(mode="after")
    def _motion_rows(self):
        for k, row in enumerate(self.motion):
            if len(row) != 4:
                raise ValueError(f"bodies.{self.name}.motion[{k}] = {row!r}: expected [t, vx, vy, vz]")
        times = [row[0] for row in self.motion]
        if any(b <= a for a, b in zip(times, times[1:])):
            raise ValueError(f"bodies.{self.name}.motion: times {times!r} must increase")
        return self


class Numerics(Strict):
    spacing: float = Field(gt=0, le=1.0e3, description="initial particle spacing dx [m]")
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
    artificial_stress_epsilon: float = Field(
        0.0, ge=0, le=1.0, description="Monaghan/Gray artificial stress epsilon [-] (paper: 0.3; see docs/design.md)"
    )
    artificial_stress_exponent: int = Field(4, ge=1, le=12, description="artificial stress exponent n [-]")
    xsph_epsilon: float = Field(0.1, ge=0, le=1.0, description="XSPH epsilon-bar [-], paper Eq. 7")
    neighbor_skin: float = Field(0.2, ge=0, le=1.0, description="Verlet skin of the neighbour list, fraction of h [-]")


class Time(Strict):
    end_time: float = Field(ge=0, description="simulated time to reach [s]")
    output_interval: float = Field(gt=0, description="time between rows of timeseries.csv [s]")
    snapshot_interval: float = Field(gt=0, description="time between particle snapshots [s]")
    check_interval_steps: int = Field(50, ge=1, description="steps between instability checks [-]")
    checkpoint_interval_steps: int = Field(
        0, ge=0, description="steps between checkpoints [-] (0: by wall time only)"
    )
    checkpoint_wall_seconds: float = Field(
        600.0, gt=0, description="wall time between checkpoints [s]; also written on Ctrl-C and SIGTERM"
    )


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
        bodies: list[BodyConfig] = []

        @model_validator(mode="after")
        def _intervals(self):
            if self.time.snapshot_interval < self.time.output_interval:
                raise ValueError(
                    f"time.snapshot_interval = {self.time.snapshot_interval!r}: expected >= "
                    f"time.output_interval ({self.time.output_interval!r})"
                )
            names = [b.name for b in self.bodies]
            if len(set(names)) != len(names):
                raise ValueError(f"bodies: names {names!r} must be unique")
            return self

    return CaseConfig

