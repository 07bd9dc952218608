r"""Closed forms for a plate floating on water: the Winkler foundation :math:`k = \rho_w g`.

Thin (Kirchhoff) plate of flexural rigidity :math:`D = Eh^3/(12(1-\nu^2))`, characteristic length
:math:`l = (D/k)^{1/4}`. Under a point load P the infinite plate deflects (Hertz 1884; Wyman 1950)

.. math:: w(r) = -\frac{P l^2}{2\pi D}\,\mathrm{kei}(r/l), \qquad w(0) = \frac{P}{8\sqrt{Dk}}

(:func:`point_load_deflection`). A load spread over a disc of radius a, and the shear deformation a
plate of finite thickness adds, follow from the Hankel transform of the plate equation. With the shear
compliance :math:`s = D/(\kappa G h)` (Mindlin, :math:`\kappa = 5/6`; :math:`s = 0`: Kirchhoff), the
plate on the foundation obeys :math:`D\nabla^4 w = (1 - s\nabla^2)(q - k w)`, so

.. math:: w(r) = \frac{P}{2\pi}\int_0^\infty \frac{2 J_1(\xi a)}{\xi a}\,
          \frac{1 + s\xi^2}{D\xi^4 + k(1 + s\xi^2)}\,J_0(\xi r)\,\xi\,d\xi

(:func:`disc_load_deflection`). For :math:`s = 0, a \to 0` it is the Kelvin-function form above (a test
holds the two together).

:func:`free_disc_ratio` is the thin plate of finite radius R with a free edge under a central point load:
:math:`w = -\frac{P l^2}{2\pi D}\mathrm{kei}(\rho) + A\,\mathrm{ber}(\rho) + B\,\mathrm{bei}(\rho)`,
:math:`\rho = r/l`, with A and B from a free edge (no radial moment, no Kirchhoff shear) at
:math:`\rho = R/l`, using :math:`\nabla^2\mathrm{ber} = -\mathrm{bei}`,
:math:`\nabla^2\mathrm{bei} = \mathrm{ber}`, :math:`\nabla^2\mathrm{kei} = \mathrm{ker}`. Its ratio to the
infinite plate tells how large a sheet must be for its edge not to matter.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import integrate, special

__all__ = ["plate_parameters", "point_load_deflection", "disc_load_deflection", "free_disc_ratio"]


def plate_parameters(youngs_modulus: float, poisson_ratio: float, thickness: float, foundation: float,
                     shear_factor: float = 5.0 / 6.0) -> dict:
    """D [N m], l [m] and the Mindlin shear compliance s = D / (kappa G h) [m^2]."""
    rigidity = youngs_modulus * thickness**3 / (12.0 * (1.0 - poisson_ratio**2))
    shear_modulus = youngs_modulus / (2.0 * (1.0 + poisson_ratio))
    return dict(rigidity=rigidity, length=(rigidity / foundation) ** 0.25,
                shear_compliance=rigidity / (shear_factor * shear_modulus * thickness))


def point_load_deflection(r, load: float, rigidity: float, foundation: float) -> np.ndarray:
    """Thin infinite plate under a point load ``load`` [N]: w(r) [m], downward positive."""
    length = (rigidity / foundation) ** 0.25
    return -load * length**2 / (2.0 * math.pi * rigidity) * special.kei(np.abs(np.asarray(r, float)) / length)


def disc_load_deflection(r, load: float, radius: float, rigidity: float, foundation: float,
                         shear_compliance: float = 0.0) -> np.ndarray:
    """Infinite plate (Kirchhoff, or Mindlin with ``shear_compliance`` > 0) under ``load`` [N] spread evenly
    over a disc of ``radius`` [m]: w(r) [m], downward positive (module docstring)."""
    length = (rigidity / foundation) ** 0.25
    a, s = radius / length, shear_compliance / length**2  # in units of l: D -> 1, k -> 1

    def integrand(t, rho):
        spread = 1.0 if a == 0 else 2.0 * special.j1(t * a) / (t * a) if t > 0 else 1.0
        return spread * (1.0 + s * t * t) / (t**4 + 1.0 + s * t * t) * special.j0(t * rho) * t

    out = []
    for rho in np.atleast_1d(np.abs(np.asarray(r, float)) / length):
        top = 60.0 / max(a, 0.05)
        edges = np.linspace(0.0, top, 400)
        total = sum(integrate.quad(integrand, e0, e1, args=(rho,), limit=200, epsabs=1e-13, epsrel=1e-11)[0]
                    for e0, e1 in zip(edges[:-1], edges[1:]))
        out.append(load / (2.0 * math.pi) * total / (rigidity / length**2))
    return np.asarray(out).reshape(np.shape(r))


def free_disc_ratio(radius_over_length: float, poisson_ratio: float, rho) -> np.ndarray:
    """w of a thin free circular plate of radius R (``radius_over_length`` = R/l) under a central point
    load, over w of the infinite plate, at ``rho`` = r/l (module docstring)."""
    b, nu = float(radius_over_length), float(poisson_ratio)

    def moment(f, fp, lap):  # w'' + nu w'/rho = lap - (1 - nu) w'/rho
        return lap - (1.0 - nu) * fp / b

    # columns: ber, bei; right-hand side: minus the kei part (w_inf = -kei in units of P l^2/(2 pi D))
    m = np.array([[moment(special.ber(b), special.berp(b), -special.bei(b)),
                   moment(special.bei(b), special.beip(b), special.ber(b))],
                  [-special.beip(b), special.berp(b)]])
    rhs = -np.array([-moment(special.kei(b), special.keip(b), special.ker(b)), -special.kerp(b)])
    a_coef, b_coef = np.linalg.solve(m, rhs)
    rho = np.asarray(rho, float)
    w_inf = -special.kei(rho)
    return (w_inf + a_coef * special.ber(rho) + b_coef * special.bei(rho)) / w_inf
