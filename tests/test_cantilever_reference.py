"""The Timoshenko reference of the cantilever case against independent solutions of the same theory."""

import numpy as np

from icesph.cases.cantilever.reference import (_omega, timoshenko_modes, timoshenko_static_tip_deflection,
                                               timoshenko_tip_deflection)

BEAM = dict(length=2.0, thickness=0.2, density=1000.0, youngs_modulus=1e8, poisson_ratio=0.3)


def _fe_timoshenko_frequencies(length, thickness, density, youngs_modulus, poisson_ratio, elements=400, kappa=5 / 6):
    # Two-node Timoshenko elements (linear w and psi, one-point shear integration, which is free of locking) with
    # a consistent mass that includes rotary inertia; clamped at x = 0. An independent discretisation of the same
    # equations: it converges to the exact frequencies as (element length)^2.
    e_ps = youngs_modulus / (1 - poisson_ratio**2)
    g = youngs_modulus / (2 * (1 + poisson_ratio))
    ei, kga = e_ps * thickness**3 / 12, kappa * g * thickness
    mu, rho_i = density * thickness, density * thickness**3 / 12
    le = length / elements
    n = 2 * (elements + 1)
    k = np.zeros((n, n))
    m = np.zeros((n, n))
    b_bend = np.array([0, -1, 0, 1]) / le  # psi'
    b_shear = np.array([-1 / le, -0.5, 1 / le, -0.5])  # w' - psi at the midpoint
    ke = ei * le * np.outer(b_bend, b_bend) + kga * le * np.outer(b_shear, b_shear)
    lin = le / 6 * np.array([[2, 1], [1, 2]])
    me = np.zeros((4, 4))
    me[np.ix_([0, 2], [0, 2])] = mu * lin
    me[np.ix_([1, 3], [1, 3])] = rho_i * lin
    for e in range(elements):
        idx = np.arange(2 * e, 2 * e + 4)
        k[np.ix_(idx, idx)] += ke
        m[np.ix_(idx, idx)] += me
    free = np.arange(2, n)
    kk, mm = k[np.ix_(free, free)], m[np.ix_(free, free)]
    c = np.linalg.cholesky(mm)
    ci = np.linalg.inv(c)
    lam = np.linalg.eigvalsh(ci @ kk @ ci.T)
    return np.sqrt(np.sort(lam))


def test_timoshenko_frequencies_match_an_independent_finite_element_solution():
    omega, _, _ = timoshenko_modes(**BEAM, modes=4)
    fe = _fe_timoshenko_frequencies(**BEAM)[:4]
    assert np.allclose(omega, fe, rtol=2e-4), omega / fe - 1


def test_timoshenko_tends_to_euler_bernoulli_for_a_slender_beam():
    slender = dict(BEAM, thickness=0.002)
    omega, _, _ = timoshenko_modes(**slender, modes=4)
    eb, _ = _omega(*slender.values(), 4)
    assert np.allclose(omega, eb, rtol=1e-4), omega / eb - 1
    # and at L/H = 10 shear and rotary inertia lower the first frequency by 0.5 to 1.5%
    omega, _, _ = timoshenko_modes(**BEAM, modes=1)
    eb, _ = _omega(*BEAM.values(), 1)
    assert 0.985 < omega[0] / eb[0] < 0.995


def test_timoshenko_response_averages_to_the_static_deflection_with_shear():
    # a load held for ever: the oscillation about the static deflection P L^3 / (3 E' I) + P L / (kappa G H)
    # averages out over many periods
    t = np.linspace(0.0, 150.0, 300001)
    w = timoshenko_tip_deflection(t, load=-1000.0, duration=1e9, **BEAM)
    static = timoshenko_static_tip_deflection(2.0, 0.2, 1e8, 0.3, -1000.0)
    assert abs(np.mean(w) / static - 1.0) < 2e-3
    # it starts from rest, up to the static share of the modes beyond the eighth that the series leaves out
    # (2e-4 of the deflection)
    assert abs(w[0]) < 1e-3 * abs(static)
