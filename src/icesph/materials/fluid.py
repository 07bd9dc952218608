r"""Water for weakly compressible SPH: the linear equation of state and the water's numerical constants.

.. math:: p = c_0^2 (\rho - \rho_0),

with a sound speed :math:`c_0` far above the flow's (at least ten times its largest speed keeps the density
within about 1% of :math:`\rho_0`; checked before a run, :mod:`icesph.water.tank`). The water's pair terms
(continuity with density diffusion, pressure, viscosity) are :mod:`icesph.sph.fluid`; this object carries
what the water has of its own, as an ice material carries its moduli.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["WeaklyCompressibleFluid", "DIFFUSION_FORMS"]

#: the density diffusion's forms (:mod:`icesph.sph.fluid`)
DIFFUSION_FORMS = ("fourtakas", "renormalised")


@dataclass(frozen=True, kw_only=True)
class WeaklyCompressibleFluid:
    """density: rho0 [kg/m^3]; sound_speed: c0 [m/s]; viscosity_alpha: Monaghan's artificial viscosity alpha
    [-] (the kinematic viscosity it acts as is about alpha h c0 / 8 in 2D, / 10 in 3D); diffusion: the density
    diffusion's delta [-] (DualSPHysics' default 0.1); diffusion_form: "fourtakas" (Fourtakas et al. 2019,
    DualSPHysics' default) or "renormalised" (Antuono et al. 2010: exact for a density linear in space where
    the ice or a wall cuts the water's kernel off; :mod:`icesph.sph.fluid`)."""

    density: float = 1000.0
    sound_speed: float
    viscosity_alpha: float = 0.1
    diffusion: float = 0.1
    diffusion_form: str = "fourtakas"

    def __post_init__(self):
        for key in ("density", "sound_speed"):
            value = getattr(self, key)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"water.{key} must be a finite number > 0, got {value!r}")
        for key in ("viscosity_alpha", "diffusion"):
            value = getattr(self, key)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"water.{key} must be a finite number >= 0, got {value!r}")
        if self.diffusion_form not in DIFFUSION_FORMS:
            raise ValueError(f"water.diffusion_form must be one of {', '.join(DIFFUSION_FORMS)}, "
                             f"got {self.diffusion_form!r}")

    @property
    def p_wave_speed(self) -> float:
        """The fastest wave, the sound speed c0 [m/s]: it sets the water's time step."""
        return self.sound_speed

    def pressure(self, rho) -> np.ndarray:
        """p [Pa] at density ``rho`` [kg/m^3]."""
        return self.sound_speed ** 2 * (np.asarray(rho, dtype=float) - self.density)

    def density_at(self, pressure) -> np.ndarray:
        """rho [kg/m^3] at ``pressure`` [Pa] (the inverse of :meth:`pressure`)."""
        return self.density + np.asarray(pressure, dtype=float) / self.sound_speed ** 2
