"""Engineering ice-resistance estimates: Lindqvist (1989), Riska et al. (1997), Froude scaling.

References: the formulas in shared/reference/ice-resistance.md (Riska 2011; Su, Riska & Moan 2010), each term
checked on its own at inputs where it reduces to a number worked by hand, so that each pitfall listed there
(a constant in place of 27/64 over the root, the misplaced parenthesis in R_s, knots left unconverted, both
speed factors on all terms, Riska's C1 left in kN) gives a different number. Lindqvist's formula is
dimensionally consistent, so Froude scaling must carry it exactly (forces x lambda^3).
"""

import math

import pytest

from icesph.resistance import (KNOT, IceSheet, ShipForIce, estimates_table, froude_scale, lindqvist, riska,
                               riska_model_scale, ship_from_hull)

G, RHO_W = 9.81, 1025.0


def ship(phi=45.0, alpha=45.0, **kw):
    base = dict(length=100.0, beam=20.0, draft=10.0, stem_angle_deg=phi, entrance_angle_deg=alpha,
                bow_length=30.0, parallel_midbody_length=50.0)
    base.update(kw)
    return ShipForIce(**base)


def ice(**kw):
    base = dict(thickness=1.0, flexural_strength=500e3, youngs_modulus=5e9, friction=0.1, poisson_ratio=0.3,
                density=900.0, water_density=RHO_W)
    base.update(kw)
    return IceSheet(**base)


def test_crushing_without_friction_is_half_sigma_h2_tan_phi():
    r = lindqvist(ship(phi=25.0, alpha=30.0), ice(friction=0.0), 0.0)
    assert r.crushing == pytest.approx(0.5 * 500e3 * 1.0 * math.tan(math.radians(25.0)), rel=1e-12)


def test_crushing_with_friction_at_45_deg():
    # phi = alpha = 45: tan psi = 1 / sin 45 = sqrt 2, cos psi = 1/sqrt 3; cos phi / cos psi = sqrt(3/2)
    mu = 0.1
    r = lindqvist(ship(), ice(friction=mu), 0.0)
    expected = 0.5 * 500e3 * (1 + mu * math.sqrt(1.5)) / (1 - mu * math.sqrt(1.5))
    assert r.crushing == pytest.approx(expected, rel=1e-12)


def test_bending_has_27_over_64_and_the_characteristic_root():
    # alpha = 90, phi = 45: psi = 45; with E = 12 (1 - nu^2) g rho_w the root is 1 m^0.5, so
    # R_b = 27/64 sigma_b B h^1.5 (tan psi + mu cos phi / cos psi)(1 + 1/cos psi) = 27/64 sigma_b B (1 + mu)(1 + sqrt 2)
    mu, nu = 0.1, 0.3
    e = 12 * (1 - nu * nu) * G * RHO_W
    r = lindqvist(ship(alpha=90.0), ice(friction=mu, youngs_modulus=e, poisson_ratio=nu), 0.0)
    assert r.bending == pytest.approx(27 / 64 * 500e3 * 20.0 * (1 + mu) * (1 + math.sqrt(2)), rel=1e-12)
    # h^1.5 and E^-1/2: four times thicker ice, sixteen times stiffer: 8 / 4 = 2 times the bending term
    r2 = lindqvist(ship(alpha=90.0), ice(friction=mu, youngs_modulus=16 * e, poisson_ratio=nu, thickness=4.0), 0.0)
    assert r2.bending == pytest.approx(2 * r.bending, rel=1e-12)


def test_submersion_with_the_sliding_term_outside_the_denominator():
    # phi = alpha = 45: sqrt(1/sin^2 phi + 1/tan^2 alpha) = sqrt 3 and T cos phi cos psi sqrt 3 = T / sqrt 2;
    # B = 2T makes T (B + T)/(B + 2T) = 0.75 T
    mu, L, B, T = 0.1, 100.0, 20.0, 10.0
    r = lindqvist(ship(), ice(friction=mu), 0.0)
    bracket = 0.75 * T + mu * (0.7 * L - T - B / 4 + T / math.sqrt(2))
    assert r.submersion == pytest.approx((RHO_W - 900.0) * G * 1.0 * B * bracket, rel=1e-12)
    assert lindqvist(ship(), ice(friction=0.0), 0.0).submersion == pytest.approx((RHO_W - 900) * G * B * 0.75 * T, rel=1e-12)


def test_each_speed_factor_on_its_own_terms():
    # at V = sqrt(g h) the breaking terms carry 1 + 1.4; the submersion term 1 + 9.4 V / sqrt(g L) = 1 + 0.94
    # (h = 1 m, L = 100 m): not the same factor on all three terms
    s, i = ship(), ice()
    r0 = lindqvist(s, i, 0.0)
    v = math.sqrt(G * 1.0)
    r = lindqvist(s, i, v)
    assert r0.total == pytest.approx(r0.crushing + r0.bending + r0.submersion, rel=1e-12)
    assert r.total == pytest.approx(2.4 * (r0.crushing + r0.bending) + 1.94 * r0.submersion, rel=1e-12)


def test_lindqvist_is_froude_consistent():
    # a 1:20 model in model ice at V; the same at full scale (lengths, h, strength, E x 20; V x sqrt 20):
    # every term and the total x 20^3, to round-off. A dimensional constant in place of 27/64 / root fails here.
    lam = 20.0
    model_ship, model_ice = ship(phi=25.0, alpha=30.0).scaled(1 / lam), ice(friction=0.08).scaled(1 / lam)
    v = 0.3
    rm = lindqvist(model_ship, model_ice, v)
    rf = lindqvist(model_ship.scaled(lam), model_ice.scaled(lam), froude_scale(v, "speed", lam))
    for k in ("crushing", "bending", "submersion", "total"):
        assert getattr(rf, k) == pytest.approx(froude_scale(getattr(rm, k), "force", lam), rel=1e-12)


def test_riska_worked_by_hand_in_newtons():
    # B = 20, T = 10 (2T/B + 1 = 2), L = 100, L_par = 50, L_bow = 30, h = 1, phi = 100/2.1 deg
    # (1 + 0.021 phi = 2, 1 + 0.063 phi = 4):
    # C1 = 0.23*20*50/2 + 2 (4.58*20 + 1.47*30 + 0.29*20*30) = 115 + 619.4 = 734.4 kN
    # C2 = 4 (18.9 + 0.67*20) + 1.55 (1 + 0.6) 400 / 10 = 129.2 + 99.2 = 228.4 kN/(m/s)
    s = ship(phi=100 / 2.1)
    assert riska(s, 1.0, 0.0) == pytest.approx(734.4e3, rel=1e-12)
    assert riska(s, 1.0, 2.0) == pytest.approx(734.4e3 + 2 * 228.4e3, rel=1e-12)


def test_riska_at_model_scale_goes_through_full_scale():
    lam = 20.0
    m = ship(phi=25.0, alpha=30.0).scaled(1 / lam)
    r = riska_model_scale(m, 0.04, 0.2, lam)
    assert r == pytest.approx(riska(m.scaled(lam), 0.04 * lam, 0.2 * math.sqrt(lam)) / lam ** 3, rel=1e-12)
    # Riska is not Froude consistent, so estimating the model directly would not give this
    assert abs(riska(m, 0.04, 0.2) / r - 1) > 0.05


def test_froude_scale_rules():
    lam = 20.0
    assert froude_scale(5.36, "length", lam) == pytest.approx(107.2)
    assert froude_scale(1.0, "speed", lam) == pytest.approx(math.sqrt(20))
    assert froude_scale(1.0, "time", lam) == pytest.approx(math.sqrt(20))
    assert froude_scale(1.0, "force", lam) == pytest.approx(8000.0)
    assert froude_scale(12.5e3, "strength", lam) == pytest.approx(250e3)
    assert froude_scale(879.0, "density", lam) == 879.0 and froude_scale(0.1, "friction", lam) == 0.1
    assert froude_scale(froude_scale(0.7, "force", lam), "force", lam, to="model") == pytest.approx(0.7)
    with pytest.raises(ValueError, match="quantity = 'speeds'"):
        froude_scale(1.0, "speeds", lam)


def test_table_speeds_in_knots_and_metres_per_second():
    lam = 20.0
    s, i = ship(phi=25.0, alpha=30.0).scaled(1 / lam), ice().scaled(1 / lam)
    v_model = 3 * KNOT / math.sqrt(lam)  # 3 knots at full scale
    (row,) = estimates_table(s, i, [v_model], lam)
    assert row["speed_full"] == pytest.approx(1.5433, abs=1e-4) and row["speed_full_knots"] == pytest.approx(3.0)
    assert row["lindqvist_full"] == pytest.approx(lindqvist(s.scaled(lam), i.scaled(lam), 3 * KNOT).total, rel=1e-12)
    assert row["riska_full"] == pytest.approx(riska(s.scaled(lam), i.thickness * lam, 3 * KNOT), rel=1e-12)


def test_ship_from_the_parametric_hull_measures_its_angles():
    s = ship_from_hull()
    assert s.stem_angle_deg == pytest.approx(25.0, abs=1e-6)
    assert s.entrance_angle_deg == pytest.approx(30.0, abs=1e-6)
    assert s.flare_angle_deg == pytest.approx(math.degrees(math.atan(math.tan(math.radians(25)) / 0.5)), abs=1e-6)
    assert s.beam == pytest.approx(0.95) and 4.9 < s.length < 5.36


@pytest.mark.parametrize("make, message", [
    (lambda: lindqvist(ship(phi=80.0, alpha=10.0), ice(friction=0.9), 1.0), "ice.friction = 0.9: with stem angle"),
    (lambda: lindqvist(ship(), ice(), -1.0), "speed = -1.0: expected a speed >= 0 in m/s"),
    (lambda: lindqvist(ship(phi=90.0, alpha=30.0), ice(), 1.0), "ship.flare_angle_deg = 90.0: expected below 90"),
    (lambda: ship(flare_angle_deg=95.0), "ship.flare_angle_deg = 95.0: expected an angle in (0, 90] deg"),
    (lambda: ice(density=1100.0), "ice.density = 1100.0: expected below the water density"),
    (lambda: ship(beam=0.0), "ship.beam = 0.0: expected a finite number > 0"),
])
def test_bad_inputs(make, message):
    with pytest.raises(ValueError) as e:
        make()
    assert str(e.value).startswith(message) and "\n" not in str(e.value)
