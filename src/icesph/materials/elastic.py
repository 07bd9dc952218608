r"""Hypoelastic isotropic Hooke's law with the Jaumann rate.

.. math::

    \dot\sigma = 2G\left(D - \tfrac13 \operatorname{tr}(D) I\right) + K \operatorname{tr}(D) I
                 + \Omega\sigma - \sigma\Omega,

integrated over one step as :math:`\sigma^{n+1} = \sigma^n + \Delta t\,\dot\sigma`, with the velocity
gradient taken at the half step (see :mod:`icesph.integration`). Plane strain in 2D: :math:`D_{zz} = 0` but
:math:`\sigma_{zz}` evolves.
"""

import functools
import math
from dataclasses import dataclass

import warp as wp

from ..types import DeviceFunctions, mat_type
from .objective import objective_helpers

__all__ = ["IsotropicElastic", "LinearElastic", "elastic_device"]


@dataclass(frozen=True, kw_only=True)
class IsotropicElastic:
    """The isotropic elastic part every solid material shares.

    youngs_modulus: E [Pa]; poisson_ratio: nu [-], in (-1, 0.5); density: reference density rho0 [kg/m^3]
    (default: sea ice, 917).
    """

    youngs_modulus: float
    poisson_ratio: float
    density: float = 917.0

    def __post_init__(self):
        if not (math.isfinite(self.density) and self.density > 0):
            raise ValueError(f"density must be > 0 kg/m^3, got {self.density}")
        if not (math.isfinite(self.youngs_modulus) and self.youngs_modulus > 0):
            raise ValueError(f"youngs_modulus must be > 0 Pa, got {self.youngs_modulus}")
        if not -1.0 < self.poisson_ratio < 0.5:
            raise ValueError(f"poisson_ratio must be in (-1, 0.5), got {self.poisson_ratio}")

    @property
    def shear_modulus(self) -> float:
        """G = E / (2 (1 + nu)) [Pa]."""
        return self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))

    @property
    def bulk_modulus(self) -> float:
        """K = E / (3 (1 - 2 nu)) [Pa]."""
        return self.youngs_modulus / (3.0 * (1.0 - 2.0 * self.poisson_ratio))

    @property
    def bulk_sound_speed(self) -> float:
        """c0 = sqrt(K / rho0) [m/s], the speed used by the artificial viscosity."""
        return math.sqrt(self.bulk_modulus / self.density)

    @property
    def p_wave_speed(self) -> float:
        """c_p = sqrt((K + 4G/3) / rho0) [m/s], the fastest elastic wave: it sets the time step."""
        return math.sqrt((self.bulk_modulus + 4.0 * self.shear_modulus / 3.0) / self.density)


@dataclass(frozen=True, kw_only=True)
class LinearElastic(IsotropicElastic):
    """Isotropic linear (hypo)elastic solid; see the module."""

    def device(self, F) -> DeviceFunctions:
        return elastic_device(F)

    def device_params(self, F):
        p = elastic_device(F).Params()
        p.shear_modulus = F(self.shear_modulus)
        p.bulk_modulus = F(self.bulk_modulus)
        return p


@functools.cache
def elastic_device(F):
    M = mat_type(F)
    obj = objective_helpers(F)

    @wp.struct
    class Params:
        shear_modulus: F
        bulk_modulus: F

    @wp.func
    def update(sigma: M, eps_p: F, grad_v: M, dt: F, p: Params):
        return obj.hooke_trial(sigma, grad_v, dt, p.shear_modulus, p.bulk_modulus), eps_p

    @wp.func
    def energy_density(sigma: M, p: Params) -> F:
        return obj.elastic_energy(sigma, p.shear_modulus, p.bulk_modulus)

    @wp.func
    def shear_stiffness(eps_p: F, p: Params) -> F:
        """The shear modulus the material still has (the hourglass control's stiffness) [Pa]."""
        return p.shear_modulus

    return DeviceFunctions(Params=Params, update=update, energy_density=energy_density,
                           shear_stiffness=shear_stiffness)
