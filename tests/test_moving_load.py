"""The moving load's reference (:mod:`icesph.water.moving_load`): the steady deflection of a floating plate
under a line load moving below the minimum phase speed, against what it must reduce to.

* at rest it is the Winkler beam (Hetenyi 1946), with or without the water's inertia;
* its minimum phase speed is the closed form of a light plate on deep water, c_min^2 = 4 g / (3 k*),
  k*^4 = rho_w g / (3 D), and on shallow water the long wave's sqrt(g d) less what dispersion takes off;
* its phase speed is the flexural-gravity relation of the flexural-wave case (an independent code path);
* the response grows with the speed, faster with the water's added mass than on buoyancy alone; and a speed
  at or above c_min is refused.
"""

import math

import numpy as np
import pytest

from icesph.cases.flexural_wave.theory import flexural_gravity_frequency
from icesph.water import winkler_deflection
from icesph.water.moving_load import minimum_phase_speed, moving_load_deflection, phase_speed

# the floating beam's sheet (E = 1 MPa, 40 mm, nu = 0.3) on 0.2 m of water
D = 1.0e6 * 0.04**3 / (12 * (1 - 0.3**2))
RHO_I, H, RHO_W, G, DEPTH = 900.0, 0.04, 1000.0, 9.81, 0.2
P, A = 4.34, 0.01
LC = (D / (RHO_W * G)) ** 0.25


def _w(x, speed, water_inertia=True, depth=DEPTH):
    return moving_load_deflection(x, P, A, speed, D, RHO_I, H, RHO_W, G, depth, water_inertia)


@pytest.mark.parametrize("water_inertia", [True, False])
def test_at_rest_the_moving_load_is_the_winkler_beam(water_inertia):
    x = np.array([0.0, LC, 2.0 * LC, 4.0 * LC])
    ref = winkler_deflection(x, P, A, D, RHO_W * G)
    assert _w(x, 0.0, water_inertia) == pytest.approx(ref, rel=1e-6, abs=1e-6 * ref[0])


def test_the_minimum_phase_speed_of_a_light_plate_on_deep_water():
    # rho_i H k << rho_w, tanh(kd) = 1: c^2 = D k^3 / rho_w + g / k, least at k*^4 = rho_w g / (3 D)
    k_star = (RHO_W * G / (3.0 * D)) ** 0.25
    c_min, k = minimum_phase_speed(D, RHO_I, 1e-9, RHO_W, G, 100.0)
    assert c_min == pytest.approx(math.sqrt(4.0 * G / (3.0 * k_star)), rel=1e-6)
    assert k == pytest.approx(k_star, rel=1e-3)
    # on water shallow against l_c: just below the long wave's sqrt(g d), where c^2 = g d (1 - b k^2 + e k^4),
    # b = d^2 / 3 + rho_i H d / rho_w (dispersion and the plate's mass), e = D / (rho_w g) (bending), is least:
    # c_min^2 = g d (1 - b^2 / (4 e))
    d = 0.01
    b, e = d * d / 3.0 + RHO_I * H * d / RHO_W, D / (RHO_W * G)
    c_min = minimum_phase_speed(D, RHO_I, H, RHO_W, G, d)[0]
    assert c_min < math.sqrt(G * d)
    assert c_min == pytest.approx(math.sqrt(G * d * (1.0 - b * b / (4.0 * e))), rel=1e-6)


def test_the_phase_speed_is_the_flexural_gravity_relation():
    for k in (0.5, 3.0, 12.0, 40.0):
        omega = flexural_gravity_frequency(k, D, RHO_I, H, RHO_W, G, DEPTH)
        assert phase_speed(k, D, RHO_I, H, RHO_W, G, DEPTH) == pytest.approx(omega / k, rel=1e-12)


def test_the_response_grows_with_speed_and_more_with_the_water_s_added_mass():
    c_min = minimum_phase_speed(D, RHO_I, H, RHO_W, G, DEPTH)[0]
    c_plate = minimum_phase_speed(D, RHO_I, H, RHO_W, G, DEPTH, water_inertia=False)[0]
    # the buoyancy model's plate has only its own inertia: its critical speed is far above the water's
    assert c_plate == pytest.approx(math.sqrt(2.0 * math.sqrt(RHO_W * G * D) / (RHO_I * H)), rel=1e-6)
    static = float(_w(0.0, 0.0))
    water = [float(_w(0.0, f * c_min)) / static for f in (0.25, 0.5, 0.75)]
    buoyancy = [float(_w(0.0, f * c_min, water_inertia=False)) / static for f in (0.25, 0.5, 0.75)]
    assert 1.0 < water[0] < water[1] < water[2]
    assert all(b < w_ for b, w_ in zip(buoyancy, water))
    assert water[2] > 1.2 and buoyancy[2] < 1.05  # the check that the water makes the response speed-dependent


def test_a_speed_at_or_above_the_minimum_phase_speed_is_refused():
    c_min = minimum_phase_speed(D, RHO_I, H, RHO_W, G, DEPTH)[0]
    with pytest.raises(ValueError, match=r"speed = .* m/s: the steady response needs 0 <= V < c_min"):
        _w(0.0, c_min)
