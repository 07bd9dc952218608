r"""A line load moving over floating ice at a steady speed: the ice-road problem in 2D (Davys, Hosking & Sneyd
1985; Squire, Hosking, Kerr & Langhorne 1996, ch. 4), the reference of issue 28's moving-load case.

A thin elastic plate (rigidity D, density :math:`\rho_i`, thickness H) floats on inviscid water of depth d.
For a deflection :math:`w = \hat w\, e^{i(kx - \omega t)}` the water's potential flow presses on the plate
with :math:`\rho_w g w - \rho_w \omega^2 w / (k \tanh kd)`: buoyancy and the water's added mass. A load P
[N/m] moving at speed V is steady in its own frame, :math:`\omega = kV`, so the plate's stiffness at
wavenumber k is

.. math:: S(k) = D k^4 + \rho_w g - \rho_i H V^2 k^2 - \rho_w V^2 \frac{k}{\tanh kd},

and the deflection (downward positive) under a load spread evenly over :math:`|x| \le a` is

.. math:: w(x) = \frac1\pi \int_0^\infty \frac{P \sin(ka)}{ka}\, \frac{\cos kx}{S(k)}\, dk .

S vanishes first at the minimum phase speed :math:`c_{min} = \min_k c(k)`, :math:`c(k)^2 = (Dk^4 +
\rho_w g)/(\rho_w k \coth kd + \rho_i H k^2)` (the flexural-gravity relation of
:mod:`icesph.cases.flexural_wave.theory` divided by k): below it S > 0 for every k and the integral above is
the steady response, symmetric about the load; at and above it waves radiate and the steady problem needs a
radiation condition, which this module does not handle (it refuses such speeds). At V = 0 it is the Winkler
beam (:func:`icesph.water.winkler_deflection`). ``water_inertia=False`` leaves the added mass out: the
buoyancy model (Eq. 11), whose plate feels only its own inertia, and whose critical speed is the plate's
:math:`\sqrt{2\sqrt{\rho_w g D}/(\rho_i H)}`.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["phase_speed", "minimum_phase_speed", "moving_load_deflection"]


def _coth_term(k, depth: float):
    """k / tanh(k d), continued to 1/d at k = 0."""
    k = np.asarray(k, dtype=float)
    kd = k * depth
    small = kd < 1.0e-8
    return np.where(small, 1.0 / depth + k * kd / 3.0, k / np.tanh(np.where(small, 1.0, kd)))


def phase_speed(k, rigidity: float, ice_density: float, thickness: float, water_density: float, gravity: float,
                depth: float, water_inertia: bool = True) -> np.ndarray:
    """c(k) [m/s] of free flexural-gravity waves of wavenumber k [1/m] under the plate (module text);
    ``water_inertia=False``: the plate on its Winkler foundation alone."""
    k = np.asarray(k, dtype=float)
    inertia = ice_density * thickness * k * k
    if water_inertia:
        inertia = inertia + water_density * _coth_term(k, depth)
    return np.sqrt((rigidity * k**4 + water_density * gravity) / inertia)


def minimum_phase_speed(rigidity: float, ice_density: float, thickness: float, water_density: float, gravity: float,
                        depth: float, water_inertia: bool = True) -> tuple[float, float]:
    """(c_min [m/s], the wavenumber where it is reached [1/m]): the slowest free wave, the speed at which a
    moving load's steady response first breaks down. In shallow water it lies just below the long wave's
    sqrt(g d): dispersion and the plate's mass slow the waves a little before its bending speeds them up."""
    from scipy import optimize

    lc = (rigidity / (water_density * gravity)) ** 0.25

    def c(logk):
        return float(phase_speed(math.exp(logk), rigidity, ice_density, thickness, water_density, gravity, depth,
                                 water_inertia))

    grid = np.linspace(math.log(1e-4 / lc), math.log(1e3 / lc), 2001)
    values = np.array([c(g) for g in grid])
    j = int(np.argmin(values))
    if j == 0 and water_inertia:
        return float(math.sqrt(gravity * depth)), 0.0
    lo, hi = grid[max(j - 1, 0)], grid[min(j + 1, len(grid) - 1)]
    res = optimize.minimize_scalar(c, bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
    return float(res.fun), float(math.exp(res.x))


def moving_load_deflection(x, line_load: float, half_width: float, speed: float, rigidity: float, ice_density: float,
                           thickness: float, water_density: float, gravity: float, depth: float,
                           water_inertia: bool = True) -> np.ndarray:
    """The steady deflection (downward positive) [m] at x [m] from the centre of a load ``line_load`` [N/m]
    spread over |x| <= ``half_width`` moving at ``speed`` [m/s] (module text), by quadrature (scipy's QAWO up
    to 400 / l_c, beyond which 1/S falls as 1/(D k^4)). A speed at or above the minimum phase speed is a
    ValueError."""
    from scipy import integrate

    a, P, V, D = float(half_width), float(line_load), float(speed), float(rigidity)
    c_min, _ = minimum_phase_speed(D, ice_density, thickness, water_density, gravity, depth, water_inertia)
    if not 0.0 <= V < c_min:
        raise ValueError(f"speed = {V!r} m/s: the steady response needs 0 <= V < c_min = {c_min:.6g} m/s "
                         f"(at and above it waves radiate)")
    lc = (D / (water_density * gravity)) ** 0.25

    def stiffness(k):
        s = D * k**4 + water_density * gravity - ice_density * thickness * V * V * k * k
        if water_inertia:
            s -= water_density * V * V * float(_coth_term(k, depth))
        return s

    def f(k):
        load = 1.0 if k == 0.0 else math.sin(k * a) / (k * a)
        return P * load / stiffness(k) / math.pi

    xs = np.abs(np.atleast_1d(np.asarray(x, dtype=float)))
    out = np.array([integrate.quad(f, 0.0, 400.0 / lc, weight="cos", wvar=xk, limit=5000)[0] for xk in xs])
    return out.reshape(np.shape(x))
