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

__all__ = ["beta_l", "tip_deflection", "first_period", "static_tip_deflection", "timoshenko_modes",
           "timoshenko_tip_deflection", "timoshenko_static_tip_deflection", "timoshenko_first_period"]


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


def bending_modulus(youngs_modulus, poisson_ratio, plane_stress=False) -> float:
    """The modulus of a beam in bending: E' = E / (1 - nu^2) in plane strain (2D), E in plane stress (a
    narrow 3D strip with free sides)."""
    return youngs_modulus if plane_stress else youngs_modulus / (1.0 - poisson_ratio**2)


def _omega(length, thickness, density, youngs_modulus, poisson_ratio, modes, plane_stress=False):
    e_ps = bending_modulus(youngs_modulus, poisson_ratio, plane_stress)
    inertia = thickness**3 / 12.0
    mu = density * thickness
    beta = beta_l(modes) / length
    return beta**2 * math.sqrt(e_ps * inertia / mu), mu


def first_period(length, thickness, density, youngs_modulus, poisson_ratio) -> float:
    omega, _ = _omega(length, thickness, density, youngs_modulus, poisson_ratio, 1)
    return 2.0 * math.pi / float(omega[0])


def static_tip_deflection(length, thickness, youngs_modulus, poisson_ratio, load, plane_stress=False) -> float:
    """P L^3 / (3 E' I)."""
    return load * length**3 / (3.0 * bending_modulus(youngs_modulus, poisson_ratio, plane_stress) * thickness**3 / 12.0)


def tip_deflection(t, *, length, thickness, density, youngs_modulus, poisson_ratio, load, duration, modes=40):
    """Tip deflection w(L, t) [m] for times ``t`` [s] (array)."""
    t = np.asarray(t, dtype=float)[..., None]
    omega, mu = _omega(length, thickness, density, youngs_modulus, poisson_ratio, modes)
    amp = 4.0 * load / (mu * length * omega**2)
    loaded = 1.0 - np.cos(omega * t)
    after = np.cos(omega * (t - duration)) - np.cos(omega * t)
    return np.sum(amp * np.where(t <= duration, loaded, after), axis=-1)


# -- Timoshenko beam ------------------------------------------------------------------------------------
#
# Free vibration w(x) e^{i omega t}, rotation psi(x), shear force Q = kappa G A (w' - psi), moment M = E' I psi':
#     w' = psi + Q / (kappa G A),  psi' = M / (E' I),  Q' = -mu omega^2 w,  M' = -Q - rho I omega^2 psi,
# a constant-coefficient system z' = A(omega) z, z = (w, psi, Q, M), so z(x) = exp(A x) z(0). Clamped at
# x = 0 (w = psi = 0), free at L (Q = M = 0): omega is a natural frequency when the (Q, M) block of
# exp(A L) acting on (Q(0), M(0)) is singular. The modes are orthogonal with the mass
# int (mu w_m w_n + rho I psi_m psi_n) dx, and a tip force P(t) drives mode n with phi_n(L) P(t) / m_n.


def _expm(a: np.ndarray) -> np.ndarray:
    """exp(a) of a small matrix by scaling and squaring of its Taylor series (numpy has no expm)."""
    norm = float(np.abs(a).sum(axis=1).max())
    squarings = max(0, int(math.ceil(math.log2(norm))) + 1) if norm > 0.5 else 0
    b = a / 2.0**squarings
    term = np.eye(a.shape[0])
    out = term.copy()
    for k in range(1, 30):
        term = term @ b / k
        out = out + term
    for _ in range(squarings):
        out = out @ out
    return out


def _timoshenko_constants(thickness, density, youngs_modulus, poisson_ratio, shear_factor, plane_stress=False):
    e_ps = bending_modulus(youngs_modulus, poisson_ratio, plane_stress)
    g = youngs_modulus / (2.0 * (1.0 + poisson_ratio))
    inertia = thickness**3 / 12.0
    return dict(ei=e_ps * inertia, kga=shear_factor * g * thickness, mu=density * thickness,
                rho_i=density * inertia)


def _system(omega: float, c: dict) -> np.ndarray:
    w2 = omega * omega
    return np.array([
        [0.0, 1.0, 1.0 / c["kga"], 0.0],
        [0.0, 0.0, 0.0, 1.0 / c["ei"]],
        [-c["mu"] * w2, 0.0, 0.0, 0.0],
        [0.0, -c["rho_i"] * w2, -1.0, 0.0],
    ])


def _free_end_determinant(omega: float, length: float, c: dict) -> float:
    t = _expm(_system(omega, c) * length)
    return float(np.linalg.det(t[2:, 2:]))


def timoshenko_modes(*, length, thickness, density, youngs_modulus, poisson_ratio, modes=8, shear_factor=5.0 / 6.0,
                     points=2001, plane_stress=False):
    """The first ``modes`` clamped-free Timoshenko modes (plane strain: E' = E / (1 - nu^2); ``plane_stress``:
    E; shear factor kappa, rotary inertia included). Returns (omega [rad/s], tip value phi_n(L), modal mass
    m_n [kg/m])."""
    c = _timoshenko_constants(thickness, density, youngs_modulus, poisson_ratio, shear_factor, plane_stress)
    # bracket the roots on a grid fine against the Euler-Bernoulli spacing, then bisect
    eb, _ = _omega(length, thickness, density, youngs_modulus, poisson_ratio, modes + 1, plane_stress)
    grid = np.linspace(0.2 * eb[0], 1.02 * eb[-1], 40 * (modes + 1))
    vals = [_free_end_determinant(w, length, c) for w in grid]
    roots = []
    for a, b, fa, fb in zip(grid, grid[1:], vals, vals[1:]):
        if fa == 0.0 or fa * fb < 0.0:
            for _ in range(80):
                m = 0.5 * (a + b)
                fm = _free_end_determinant(m, length, c)
                if fa * fm <= 0.0:
                    b = m
                else:
                    a, fa = m, fm
            roots.append(0.5 * (a + b))
        if len(roots) == modes:
            break
    x = np.linspace(0.0, length, points)
    step = x[1] - x[0]
    omegas, tips, masses = [], [], []
    for omega in roots:
        a = _system(omega, c)
        t_end = _expm(a * length)
        # (Q(0), M(0)) in the null space of the free-end block
        _, _, vt = np.linalg.svd(t_end[2:, 2:])
        z = np.concatenate([[0.0, 0.0], vt[-1]])
        prop = _expm(a * step)
        states = np.empty((points, 4))
        for k in range(points):
            states[k] = z
            z = prop @ z
        w, psi = states[:, 0], states[:, 1]
        integrand = c["mu"] * w * w + c["rho_i"] * psi * psi
        mass = float(np.sum(0.5 * (integrand[1:] + integrand[:-1])) * step)
        omegas.append(omega)
        tips.append(w[-1])
        masses.append(mass)
    return np.array(omegas), np.array(tips), np.array(masses)


def timoshenko_static_tip_deflection(length, thickness, youngs_modulus, poisson_ratio, load, shear_factor=5.0 / 6.0,
                                     plane_stress=False):
    """P L^3 / (3 E' I) + P L / (kappa G H): bending plus shear."""
    g = youngs_modulus / (2.0 * (1.0 + poisson_ratio))
    return (static_tip_deflection(length, thickness, youngs_modulus, poisson_ratio, load, plane_stress)
            + load * length / (shear_factor * g * thickness))


def timoshenko_tip_deflection(t, *, length, thickness, density, youngs_modulus, poisson_ratio, load, duration,
                              modes=8, shear_factor=5.0 / 6.0, plane_stress=False):
    """Tip deflection w(L, t) [m] of the Timoshenko cantilever under a tip force P for 0 <= t <= duration.

    Mode-acceleration form: the exact static deflection minus the modal oscillations, so the modes left
    out miss only their (tiny) dynamic part."""
    t = np.asarray(t, dtype=float)[..., None]
    omega, tip, mass = timoshenko_modes(length=length, thickness=thickness, density=density,
                                        youngs_modulus=youngs_modulus, poisson_ratio=poisson_ratio, modes=modes,
                                        shear_factor=shear_factor, plane_stress=plane_stress)
    amp = load * tip * tip / (mass * omega**2)
    static = timoshenko_static_tip_deflection(length, thickness, youngs_modulus, poisson_ratio, load, shear_factor,
                                              plane_stress)
    loaded = static - np.sum(amp * np.cos(omega * t), axis=-1)
    after = np.sum(amp * (np.cos(omega * (t - duration)) - np.cos(omega * t)), axis=-1)
    return np.where(t[..., 0] <= duration, loaded, after)


def timoshenko_first_period(length, thickness, density, youngs_modulus, poisson_ratio, shear_factor=5.0 / 6.0,
                            plane_stress=False) -> float:
    omega, _, _ = timoshenko_modes(length=length, thickness=thickness, density=density, youngs_modulus=youngs_modulus,
                                   poisson_ratio=poisson_ratio, modes=1, shear_factor=shear_factor, points=3,
                                   plane_stress=plane_stress)
    return 2.0 * math.pi / float(omega[0])
