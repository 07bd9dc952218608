r"""Closed-form tip response of a clamped-free Euler-Bernoulli beam under a tip load step.

Modes :math:`\phi_n(x) = \cosh\beta_n x - \cos\beta_n x - s_n(\sinh\beta_n x - \sin\beta_n x)` with
:math:`1 + \cos\beta_n L \cosh\beta_n L = 0`, normalised so that :math:`\int_0^L \phi_n^2 dx = L`, hence
:math:`\phi_n(L)^2 = 4`. With mass per length :math:`\mu = \rho H` and :math:`\omega_n = \beta_n^2
\sqrt{E'I/\mu}`, :math:`I = H^3/12`, :math:`E' = E/(1-\nu^2)` (plane strain), a tip force P acting for
:math:`0 \le t \le t_1` gives

.. math::

    w(L, t) = \sum_n \frac{4P}{\mu L \omega_n^2}
    \begin{cases} 1 - \cos\omega_n t & t \le t_1 \\ \cos\omega_n (t - t_1) - \cos\omega_n t & t > t_1 \end{cases}

whose static limit :math:`\sum_n 4P/(\mu L\omega_n^2) = PL^3/(3E'I)` is checked in the tests.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["beta_l", "tip_deflection", "first_period", "static_tip_deflection"]


def beta_l(count: int) -> np.ndarray:
    """The first ``count`` roots of 1 + cos(x) cosh(x) = 0, by Newton from (2n - 1) pi / 2."""
    roots = []
    for n in range(1, count + 1):
        x = (2 * n - 1) * math.pi / 2 + (0.3 if n == 1 else 0.0)
        for _ in range(50):
            # f = cos x + 1/cosh x (same roots, well scaled), f' = -sin x - tanh x / cosh x
            f = math.cos(x) + 1.0 / math.cosh(x)
            df = -math.sin(x) - math.tanh(x) / math.cosh(x)
            step = f / df
            x -= step
            if abs(step) < 1e-15:
                break
        roots.append(x)
    return np.array(roots)


def _omega(length, thickness, density, youngs_modulus, poisson_ratio, modes):
    e_ps = youngs_modulus / (1.0 - poisson_ratio**2)
    inertia = thickness**3 / 12.0
    mu = density * thickness
    beta = beta_l(modes) / length
    return beta**2 * math.sqrt(e_ps * inertia / mu), mu


def first_period(length, thickness, density, youngs_modulus, poisson_ratio) -> float:
    omega, _ = _omega(length, thickness, density, youngs_modulus, poisson_ratio, 1)
    return 2.0 * math.pi / float(omega[0])


def static_tip_deflection(length, thickness, youngs_modulus, poisson_ratio, load) -> float:
    """P L^3 / (3 E' I)."""
    return load * length**3 / (3.0 * youngs_modulus / (1.0 - poisson_ratio**2) * thickness**3 / 12.0)


def tip_deflection(t, *, length, thickness, density, youngs_modulus, poisson_ratio, load, duration, modes=40):
    """Tip deflection w(L, t) [m] for times ``t`` [s] (array)."""
    t = np.asarray(t, dtype=float)[..., None]
    omega, mu = _omega(length, thickness, density, youngs_modulus, poisson_ratio, modes)
    amp = 4.0 * load / (mu * length * omega**2)
    loaded = 1.0 - np.cos(omega * t)
    after = np.cos(omega * (t - duration)) - np.cos(omega * t)
    return np.sum(amp * np.where(t <= duration, loaded, after), axis=-1)
