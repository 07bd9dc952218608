"""The typed case configuration. Units are SI; every default is documented here, in one place.

The ``setup`` table chooses the case geometry by its ``kind``; each shipped case registers its own setup
model (see :mod:`icesph.cases`), so its keys are validated as strictly as the common ones.
"""

from __future__ import annotations

import functools
from typing import Annotated, Literal, Union

from pydantic import Discriminator, Field, PrivateAttr, Tag, field_validator, model_validator

from ..bodies.hull import HullParameters
from ..cases.registry import setup_kinds, setup_model
from ..strict import Strict

__all__ = ["case_config_model", "setup_kind", "Case", "Material", "ElasticMaterial", "DruckerPragerMaterial", "BodyConfig",
           "Numerics", "Time", "Physics", "WaterConfig", "WaterParticlesConfig", "MATERIAL_MODELS", "WATER_MODELS"]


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
    cohesion: float | None = Field(
        None, gt=0, le=1.0e11, description="initial cohesion c0 [Pa]; or give material.tensile_strength"
    )
    tensile_strength: float | None = Field(
        None, gt=0, le=1.0e11,
        description="instead of cohesion: the intact tensile strength [Pa] in tensile_strength_state; c0 is chosen "
                    "so that the material-point driver gives it (icesph.materials.cohesion_for_strength)",
    )
    tensile_strength_state: Literal["plane-strain", "uniaxial"] = Field(
        "plane-strain", description="stress state of tensile_strength: plane-strain (a bent 2D beam) or uniaxial"
    )
    friction_angle_deg: float = Field(gt=0, lt=90, description="friction angle phi [deg], in (0, 90)")
    dilatancy_angle_deg: float | None = Field(
        None, gt=0, description="dilatancy angle psi [deg], in (0, phi]; default phi / 3 (the paper's)"
    )
    softening_modulus: float | None = Field(
        None, ge=0, le=1.0e13, description="k in c = c0 - k eps_p [Pa] (default 0); or give softening_strain"
    )
    softening_strain: float | None = Field(
        None, gt=0, le=1.0e3, description="instead of softening_modulus: eps_p at which c reaches c_R [-]"
    )
    fracture_energy: float | None = Field(
        None, gt=0, le=1.0e9,
        description="instead of softening_modulus: G_f [J/m^2]; the softening strain is 2 G_f / ((c0 - c_R) dx), "
                    "so a crack one particle wide dissipates G_f per area at any spacing (crack band)",
    )
    _band: float | None = PrivateAttr(None)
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
        if (self.cohesion is None) == (self.tensile_strength is None):
            raise ValueError(
                f"material: expected exactly one of cohesion ({self.cohesion!r}) and tensile_strength "
                f"({self.tensile_strength!r})"
            )
        given = [k for k in ("softening_modulus", "softening_strain", "fracture_energy") if getattr(self, k) is not None]
        if len(given) > 1:
            raise ValueError(
                "material: expected at most one of softening_modulus, softening_strain and fracture_energy, got "
                + ", ".join(f"{k} = {getattr(self, k)!r}" for k in given)
            )
        if self.residual_cohesion > self.initial_cohesion:
            raise ValueError(
                f"material.residual_cohesion = {self.residual_cohesion!r}: expected <= the initial cohesion "
                f"({self.initial_cohesion!r})"
            )
        return self

    @property
    def initial_cohesion(self) -> float:
        """c0 [Pa]: ``cohesion``, or the one that gives ``tensile_strength``."""
        if self.cohesion is not None:
            return self.cohesion
        from ..materials.cone import cohesion_for_strength

        return cohesion_for_strength(
            self.tensile_strength, friction_angle_deg=self.friction_angle_deg, poisson_ratio=self.poisson_ratio,
            yield_matching=self.yield_matching, state=self.tensile_strength_state,
        )

    @property
    def softening(self) -> float:
        """k [Pa]: ``softening_modulus``, or (c0 - c_R) / ``softening_strain``, or from ``fracture_energy`` and
        the particle spacing (crack band: k = (c0 - c_R)^2 dx / (2 G_f)), or 0."""
        if self.softening_strain is not None:
            return (self.initial_cohesion - self.residual_cohesion) / self.softening_strain
        if self.fracture_energy is not None:
            if self._band is None:
                raise ValueError("material.fracture_energy needs the particle spacing (a whole case file)")
            drop = self.initial_cohesion - self.residual_cohesion
            return drop * drop * self._band / (2.0 * self.fracture_energy)
        return self.softening_modulus or 0.0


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
    axis: Literal["x", "y", "z"] = Field("z", description="3D: the cylinder's axis")
    z_range: list[float] = Field([0.0, 0.0], min_length=2, max_length=2,
                                 description="3D: extent along the axis [m] (named for the default axis, z)")


class PolygonShape(Strict):
    type: Literal["polygon"]
    vertices: list[list[float]] = Field(
        min_length=3, description="vertices in the plane normal to the axis [m]: (x, y) for axis z, (y, z) for x, "
        "(z, x) for y")
    axis: Literal["x", "y", "z"] = Field("z", description="3D: the prism's axis")
    z_range: list[float] = Field([0.0, 0.0], min_length=2, max_length=2,
                                 description="3D: extent along the axis [m] (named for the default axis, z)")


class MeshShape(Strict):
    """A closed triangle mesh (STL, OBJ or PLY; 3D only), scaled, then rotated, then translated."""

    type: Literal["mesh"]
    file: str = Field(min_length=1, description="mesh file; a relative path is relative to the case file")
    scale: float | list[float] = Field(1.0, description="scale factor [-], one or (sx, sy, sz)")
    rotation_deg: list[float] = Field([0.0, 0.0, 0.0], min_length=3, max_length=3,
                                      description="rotation about the fixed x, then y, then z axis [deg]")
    translate: list[float] = Field([0.0, 0.0, 0.0], min_length=3, max_length=3, description="translation [m]")

    @model_validator(mode="after")
    def _scale(self):
        scale = self.scale if isinstance(self.scale, list) else [self.scale]
        if len(scale) not in (1, 3) or not all(0.0 < v < 1.0e6 for v in scale):
            raise ValueError(f"shape.scale = {self.scale!r}: expected a positive number or three")
        return self


class HullShape(HullParameters):
    """The parametric icebreaker hull (:mod:`icesph.bodies.hull`; 3D only): its keys, then moved by
    ``translate`` (x along the course, z up; the hull's own origin is midship on the centreline at the
    keel)."""

    translate: list[float] = Field([0.0, 0.0, 0.0], min_length=3, max_length=3,
                                   description="where the hull's origin (midship, centreline, keel) goes [m]")


Shape = Annotated[Union[BoxShape, DiscShape, PolygonShape, MeshShape, HullShape], Field(discriminator="type")]


class BodyConfig(Strict):
    """A rigid body or wall of dummy particles (``[[bodies]]``), moving with a prescribed velocity."""

    name: str = Field(min_length=1, pattern=r"^[A-Za-z][A-Za-z0-9_]*$", description="name, used in output columns")
    shape: Shape
    layers: int = Field(3, ge=1, le=16, description="particle layers below the surface [-]")
    contact: Literal["frictionless", "coulomb", "paper"] = Field(
        "frictionless", description="frictionless, unilateral contact (default), the same with Coulomb friction "
        "(friction_coefficient), or the paper's plain Eq. 9 coupling"
    )
    friction_coefficient: float = Field(
        0.0, ge=0, le=10.0, description="Coulomb friction coefficient mu between ice and body [-] (contact = coulomb)"
    )
    velocity: list[float] = Field([0.0, 0.0, 0.0], min_length=3, max_length=3, description="velocity [m/s]")
    moment_reference: list[float] | None = Field(
        None, min_length=3, max_length=3,
        description="3D: the point at t = 0 that the moment columns <name>_m* are taken about [m] (moving with the "
        "body); default the centroid of its particles")
    motion: list[list[float]] = Field(
        [], description="velocity history instead of velocity: rows [t, vx, vy, vz] [s, m/s], t increasing"
    )

    @model_validator(mode="after")
    def _motion_rows(self):
        if self.friction_coefficient > 0 and self.contact != "coulomb":
            raise ValueError(f"bodies.{self.name}.friction_coefficient = {self.friction_coefficient!r} needs "
                             f"contact = 'coulomb', got {self.contact!r}")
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
    max_neighbors: int = Field(
        0, ge=0, le=4096,
        description="entries per particle of the neighbour list [-] (0: 1.3 times the most any particle has at the start)",
    )
    hourglass: float = Field(
        0.0, ge=0, le=10.0, description="hourglass control coefficient zeta [-] (0: off; see docs/design.md)"
    )
    contact_normal: Literal["body", "ice"] = Field(
        "body", description="frictionless contact along the body's normal or the ice surface's (docs/design.md)"
    )
    neighbor_search: Literal["list", "cells"] = Field(
        "list",
        description="list: each particle's neighbours stored at a build (fastest on the CPU); cells: found again "
        "from the cell table by every pair pass (no table: under half the memory in 3D; the same results)",
    )


class Time(Strict):
    end_time: float = Field(ge=0, description="simulated time to reach [s]")
    output_interval: float = Field(gt=0, description="time between rows of timeseries.csv [s]")
    snapshot_interval: float = Field(gt=0, description="time between particle snapshots [s]")
    check_interval_steps: int = Field(50, ge=1, description="steps between instability checks [-]")
    checkpoint_interval_steps: int = Field(
        0, ge=0, description="steps between checkpoints [-] (0: by wall time only)"
    )
    checkpoint_wall_seconds: float = Field(
        600.0, gt=0, description="wall time between checkpoints [s] (the first after at most 60 s); also written on "
                     "Ctrl-C and SIGTERM"
    )


class WaterConfig(Strict):
    """The water the ice floats in (``[water]``; :mod:`icesph.water`), by buoyancy alone (``model =
    "buoyancy"``, the default: paper Eq. 11 on the ice, optional drag)."""

    model: Literal["buoyancy"] = Field("buoyancy", description="buoyancy (paper Eq. 11) or particles")
    level: float = Field(ge=-1.0e4, le=1.0e4, description="height of the water surface along -gravity [m]")
    density: float = Field(1025.0, gt=0, le=1.0e5, description="water density rho_w [kg/m^3]")
    drag_linear: float = Field(0.0, ge=0, le=1.0e6, description="linear drag lambda_1 [1/s] (0: off)")
    drag_quadratic: float = Field(0.0, ge=0, le=1.0e6, description="quadratic drag lambda_2 [1/m] (0: off)")
    current: list[float] = Field([0.0, 0.0, 0.0], min_length=3, max_length=3, description="water velocity [m/s]")
    dry_top: bool = Field(
        True, description="the ice's top face stays dry below the level (floating-ice theory); false: paper Eq. 11 alone"
    )


class WaterParticlesConfig(Strict):
    """Water as particles (``[water] model = "particles"``; :mod:`icesph.sph.fluid`): weakly compressible SPH
    in a tank with walls, filled to ``level`` (under the ice, to the ice's bottom) at rest and in hydrostatic
    equilibrium, unless the case lays out its own water (the dam break's column). The tank's walls are a
    body named ``tank``; its load is ``tank_f*`` (the ice's) and ``tank_water_f*`` (the water's)."""

    model: Literal["particles"]
    level: float = Field(ge=-1.0e4, le=1.0e4, description="height of the water surface along -gravity [m]")
    density: float = Field(1000.0, gt=0, le=1.0e5, description="water density rho_w = rho_0 of the equation of state "
                           "[kg/m^3]")
    depth: float = Field(gt=0, le=1.0e4, description="the tank's bottom lies this far below the level [m]")
    tank_x: list[float] = Field(min_length=2, max_length=2, description="the tank's inner walls along x [m]")
    tank_y: list[float] | None = Field(None, min_length=2, max_length=2,
                                       description="3D: the tank's inner walls along y [m]")
    wall_height: float | None = Field(None, ge=0, le=1.0e4,
                                      description="the walls reach this far above the level [m] (default: the depth)")
    sound_speed: float = Field(gt=0, le=1.0e5, description="c_0 of the equation of state [m/s]: at least 10 times the "
                               "largest flow speed (checked against max_flow_speed)")
    max_flow_speed: float | None = Field(
        None, gt=0, le=1.0e4, description="the largest flow speed the case expects [m/s] (default: the larger of "
        "sqrt(2 g depth) and the bodies' speeds); the sound speed must be at least 10 times it")
    spacing_ratio: Literal[1, 2] | None = Field(
        None, description="the water's particle spacing over numerics.spacing [-]: 1 or 2 (default: 1 in 2D, 2 in 3D)")
    kernel: Literal["wendland-c2", "cubic-spline"] = Field(
        "wendland-c2", description="the kernel of the water's pairs: Wendland C2 (default), or the ice's cubic B-spline")
    h_over_dx: float = Field(2.0, ge=0.8, le=3.0, description="the water's smoothing length over its spacing [-]: at "
                             "2 (DualSPHysics' 3D default) water at rest stays at rest; the B-spline at 1.3 or 1.6 and "
                             "the Wendland kernel at 1.3 let its square lattice slip along its diagonals")
    diffusion: float = Field(0.1, ge=0, le=1.0, description="density diffusion delta [-]")
    diffusion_form: Literal["fourtakas", "renormalised"] = Field(
        "fourtakas", description="the density diffusion's form: Fourtakas et al. 2019 (DualSPHysics' default) or "
        "Antuono et al. 2010's renormalised one, exact for a density linear in space where the ice or a wall cuts "
        "the water's kernel off (one more pass over the water)")
    viscosity_alpha: float = Field(0.1, ge=0, le=10.0, description="the water's artificial viscosity alpha [-] "
                                   "(PySPH's WCSPH default)")
    cfl: float = Field(0.25, gt=0, le=1.0, description="Courant number on the water's sound speed [-]")
    damping_length: float = Field(0.0, ge=0, le=1.0e4, description="damping zones this long at the tank's two ends "
                                  "along x [m] (0: none)")
    damping_rate: float = Field(0.0, ge=0, le=1.0e6, description="the damping zones' velocity relaxation rate at the "
                                "walls [1/s]")
    settling_rate: float = Field(0.0, ge=0, le=1.0e6, description="a relaxation of every water particle's velocity "
                                 "at this rate [1/s] until settling_time, to reach a static state (0: none)")
    settling_time: float = Field(0.0, ge=0, le=1.0e6, description="the settling ends at this time [s]")
    ice_substeps: Literal["auto"] | Annotated[int, Field(ge=1, le=64)] = Field(
        1, description="the ice's steps within one of the water's [-]: 1 (one step for both, the shorter), a number, "
        "or \"auto\" (as many as fit into the water's step); the water's load on the ice is held between the water's "
        "steps (icesph.integration.multirate)")

    @field_validator("ice_substeps", mode="before")
    @classmethod
    def _substeps(cls, value):
        if value == "auto" or (isinstance(value, int) and not isinstance(value, bool) and 1 <= value <= 64):
            return value
        raise ValueError(f"water.ice_substeps = {value!r}: expected \"auto\" or a whole number from 1 to 64")

    @model_validator(mode="after")
    def _tank(self):
        for key in ("tank_x", "tank_y"):
            span = getattr(self, key)
            if span is not None and not span[1] > span[0]:
                raise ValueError(f"water.{key} = {span!r}: expected [lo, hi] with lo < hi")
        if self.damping_length > 0:
            if not self.damping_rate > 0:
                raise ValueError(f"water.damping_rate = {self.damping_rate!r}: expected > 0 with damping_length > 0")
            if 2.0 * self.damping_length >= self.tank_x[1] - self.tank_x[0]:
                raise ValueError(f"water.damping_length = {self.damping_length!r}: the two zones would cover the tank "
                                 f"(tank_x = {self.tank_x!r})")
        return self

    def spacing(self, numerics_spacing: float, dim: int) -> float:
        """The water's particle spacing [m]."""
        return numerics_spacing * (self.spacing_ratio or (1 if dim == 2 else 2))


def _water_model(value) -> str:
    if isinstance(value, dict):
        return value.get("model", "buoyancy")
    return getattr(value, "model", "buoyancy")


Water = Annotated[Union[Annotated[WaterConfig, Tag("buoyancy")], Annotated[WaterParticlesConfig, Tag("particles")]],
                  Discriminator(_water_model)]

#: the values of water.model
WATER_MODELS = ("buoyancy", "particles")


class Physics(Strict):
    gravity: list[float] = Field([0.0, 0.0, 0.0], min_length=3, max_length=3, description="gravity [m/s^2], (x, y, z)")


def setup_kind(table) -> str | None:
    """The ``[setup] kind`` of a raw case table when it names a shipped case, else None."""
    setup = table.get("setup") if isinstance(table, dict) else None
    kind = setup.get("kind") if isinstance(setup, dict) else None
    return kind if isinstance(kind, str) and kind in setup_kinds() else None


@functools.cache
def _any_setup():
    """What validates a ``[setup]`` whose kind names no case: a union of one model per kind, each with that kind
    alone, so that pydantic says which kinds there are (or that ``kind`` is missing) as for any other tag."""
    members = [type(f"Setup_{k}", (Strict,), {"__annotations__": {"kind": Literal[k]}}) for k in setup_kinds()]
    return Annotated[Union[tuple(members)], Field(discriminator="kind")]


@functools.cache
def case_config_model(kind: str | None = None):
    """The CaseConfig model: the common tables plus the ``[setup]`` table of the case ``kind`` (its package's
    ``Setup``; :func:`icesph.cases.registry.setup_model`), so that a case file is validated with its own case
    alone. With no kind (or one that names no case) the setup table can only be refused, by its kind."""
    setup_type = setup_model(kind) if kind is not None else _any_setup()

    class CaseConfig(Strict):
        """A whole case file."""

        case: Case
        setup: setup_type  # type: ignore[valid-type]
        material: Material | None = None
        numerics: Numerics
        time: Time
        physics: Physics = Physics()
        water: Water | None = None
        bodies: list[BodyConfig] = []

        @model_validator(mode="after")
        def _intervals(self):
            if self.material is None and getattr(self.setup, "needs_ice", True):
                raise ValueError("material: required key is missing")
            if isinstance(self.material, DruckerPragerMaterial):
                self.material._band = self.numerics.spacing  # the crack band of material.fracture_energy
            if self.time.snapshot_interval < self.time.output_interval:
                raise ValueError(
                    f"time.snapshot_interval = {self.time.snapshot_interval!r}: expected >= "
                    f"time.output_interval ({self.time.output_interval!r})"
                )
            names = [b.name for b in self.bodies]
            if len(set(names)) != len(names):
                raise ValueError(f"bodies: names {names!r} must be unique")
            self._check_water()
            return self

        def _check_water(self):
            """The [water] table against the rest of the case."""
            w = self.water
            if w is None:
                return
            if not any(self.physics.gravity):
                raise ValueError(f"physics.gravity = {self.physics.gravity!r}: expected gravity, which a [water] table "
                                 f"needs")
            if self.material is not None and self.material.density >= w.density:
                raise ValueError(f"material.density = {self.material.density!r}: expected below water.density "
                                 f"({w.density!r}) for floating ice")
            if w.model != "particles":
                return
            dim = self.case.dimension
            if dim == 3 and w.tank_y is None:
                raise ValueError("water.tank_y: required key is missing (a 3D tank has walls along y too)")
            if dim == 2 and w.tank_y is not None:
                raise ValueError(f"water.tank_y = {w.tank_y!r}: a 2D tank has walls along x only")
            g = sum(c * c for c in self.physics.gravity) ** 0.5
            body_speeds = [sum(c * c for c in b.velocity) ** 0.5 for b in self.bodies]
            body_speeds += [sum(c * c for c in row[1:]) ** 0.5 for b in self.bodies for row in b.motion]
            speed, why = (w.max_flow_speed, "water.max_flow_speed")
            if speed is None:
                speed, why = max([(2.0 * g * w.depth) ** 0.5] + body_speeds), "the larger of sqrt(2 g depth) and the bodies' speeds"
            if w.sound_speed < 10.0 * speed:
                raise ValueError(f"water.sound_speed = {w.sound_speed!r}: expected at least 10 times the largest flow "
                                 f"speed, 10 x {speed:.4g} = {10.0 * speed:.4g} m/s ({why})")

    return CaseConfig

