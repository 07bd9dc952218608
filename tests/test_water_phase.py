"""Water as a phase: the shipped water cases in their quick variants against their references, and the bad
input a water table can have, refused in one line naming the key before any work.

* the hydrostatic tank (2D): after the first half of the run, the bottom pressure within 1% of rho g d, the
  largest speed below 1e-3 sqrt(g d), the level within 1e-3 d, no particle through a wall;
* added mass: a floe pushed down from rest against the impulsive potential flow's added mass (see the case);
* a floe laid at its draft on water at rest stays there; the flexural-gravity wave's period under a sheet;
* not here: the floating beam under its load on water as particles, which falls short of the buoyancy model's
  deflection at the quick spacing too (docs/validation/water.md); its check, ``icesph check
  floating-beam-water``, runs the buoyancy model beside it and holds each point to 2%;
* every check of every water case counts the water particles that passed through a wall, a body or the ice.
"""

import numpy as np
import pytest

from icesph.cases.registry import case_module, quick_overrides
from icesph.config import load_case
from icesph.errors import CaseError
from icesph.run import Simulation, run_case


def _quick(name, extra=()):
    return load_case(name, quick_overrides(name) + list(extra))


@pytest.mark.slow
def test_hydrostatic_tank_holds_its_state(tmp_path):
    cfg = _quick("hydrostatic-tank")
    res = run_case(cfg, tmp_path / "run", progress=False, plots=False, log=lambda *a: None)
    checks = {c.name: c for c in case_module("hydrostatic-tank").check(tmp_path / "run", res.series, cfg)}
    assert all(c.passed for c in checks.values()), [(c.name, c.measured) for c in checks.values()]
    # the bottom pressure, which a wall pressure of the wrong size or a water at the wrong density would miss
    p = checks["bottom pressure [Pa]"]
    assert abs(p.measured / p.reference - 1.0) < 0.01


@pytest.mark.slow
def test_a_floe_pushed_down_carries_the_water_s_added_mass(tmp_path):
    cfg = _quick("added-mass")
    res = run_case(cfg, tmp_path / "run", progress=False, plots=False, log=lambda *a: None)
    checks = case_module("added-mass").check(tmp_path / "run", res.series, cfg)
    assert all(c.passed for c in checks), [(c.name, c.measured, c.reference) for c in checks]


@pytest.mark.parametrize("override, words", [
    (["water.sound_speed=5.0"], "water.sound_speed = 5.0: expected at least 10 times the largest flow speed"),
    (["water.spacing_ratio=3"], "water.spacing_ratio = 3"),
    (["water.depth=0.02"], "water.depth = 0.02: the ice reach"),
    (["water.tank_x=[-0.5, 0.5]"], "water.tank_x = [-0.5, 0.5]: the ice reach"),
    (["water.damping_length=1.3", "water.damping_rate=5.0"], "water.damping_length = 1.3: the two zones would cover"),
    (["water.tank_y=[0.0, 1.0]"], "water.tank_y = [0.0, 1.0]: a 2D tank has walls along x only"),
    (["water.drag_linear=3.0"], "water.drag_linear = 3.0: unknown key"),
])
def test_bad_water_tables_are_refused_in_one_line_naming_the_key(override, words):
    with pytest.raises(CaseError) as e:
        Simulation(load_case("floating-beam-water", override))
    assert words in str(e.value) and "\n" not in str(e.value).strip()


def test_a_body_too_thin_for_the_water_s_kernel_is_refused():
    body = ['bodies=[{name = "plate", layers = 2, shape = {type = "box", lo = [-0.05, -0.15, 0.0], '
            'hi = [0.05, -0.12, 0.0]}}]']
    with pytest.raises(CaseError, match=r"bodies.0.layers = 2: the water's kernel reaches 2 h_w = 0.02 m into a body; "
                                        r"expected at least 4 layers"):
        Simulation(load_case("floating-beam-water", body))


def test_no_water_is_laid_inside_a_hollow_body():
    # a box 0.4 m x 0.12 m under the sheet, a shell of 4 layers round an empty inside 0.32 m x 0.04 m (a hull, a
    # structure): the water fills the tank round it, under it too (0.03 m, three cells), and leaves its inside
    # empty, where 32 x 4 = 128 of its cells would fit (water in a hull would be carried with it, as dead weight
    # its wall never lets go). The box takes from the tank its own area and at most a gap of one and a half
    # spacings round it.
    from icesph.bodies.shapes import Box

    quick = list(case_module("floating-beam").QUICKS["floating-beam-water"])
    body = ['bodies=[{name = "box", layers = 4, shape = {type = "box", lo = [-0.2, -0.17, 0.0], '
            'hi = [0.2, -0.05, 0.0]}}]']
    sim = Simulation(load_case("floating-beam-water", quick + body))
    x = sim.state.particle_x.numpy()[sim.model.water.start:sim.model.water.end].astype(float)
    assert int(np.sum(Box((-0.16, -0.13, 0.0), (0.16, -0.09, 0.0)).depth(x, 2) > 0.0)) == 0
    dxw = sim.tank["water_spacing"]
    taken = Simulation(load_case("floating-beam-water", quick)).tank["water_particles"] - sim.tank["water_particles"]
    assert 0.4 * 0.12 <= taken * dxw**2 * (1 + 1e-9) <= (0.4 + 3 * dxw) * (0.12 + 3 * dxw), taken


def test_the_case_s_water_may_not_overlap_a_body():
    # the dam break lays out its own column; a block across it is refused before any step
    block = ['bodies=[{name = "block", layers = 4, shape = {type = "box", lo = [0.4, 0.4, 0.0], hi = [0.6, 0.6, 0.0]}}]']
    with pytest.raises(CaseError, match=r"setup: the case's water overlaps the ice or a body at"):
        Simulation(load_case("dam-break", list(case_module("dam-break").QUICK) + block))


def test_the_flexural_gravity_relation_has_the_water_wave_limits():
    # without the sheet the relation is the water's own: g k tanh(kd) at any depth, g k in deep water and
    # g d k^2 in shallow water; a sheet without water is the plate on its Winkler foundation
    from icesph.cases.flexural_wave.theory import buoyancy_frequency, flexural_gravity_frequency

    g, rho_w = 9.81, 1000.0
    for k, d in ((3.0, 0.2), (0.5, 30.0), (0.05, 0.1)):
        w = flexural_gravity_frequency(k, 0.0, 900.0, 0.0, rho_w, g, d)
        assert w**2 == pytest.approx(g * k * np.tanh(k * d), rel=1e-12)
    assert flexural_gravity_frequency(2.0, 0.0, 900.0, 0.0, rho_w, g, 50.0) ** 2 == pytest.approx(2.0 * g, rel=1e-12)
    assert flexural_gravity_frequency(0.01, 0.0, 900.0, 0.0, rho_w, g, 0.1) ** 2 == pytest.approx(
        g * 0.1 * 0.01**2, rel=1e-4)
    # a massive sheet on deep water, rho_i H k >> rho_w: the Winkler plate (the buoyancy model) again
    D, H, k = 5.0, 400.0, 3.0
    assert flexural_gravity_frequency(k, D, 900.0, H, rho_w, g, 50.0) == pytest.approx(
        buoyancy_frequency(k, D, 900.0, H, rho_w, g) * np.sqrt(1.0 / (1.0 + rho_w / (900.0 * H * k))), rel=1e-12)


@pytest.mark.slow
def test_a_sheet_on_water_has_the_flexural_gravity_period_of_the_plate_on_water(tmp_path):
    # the tank's first standing mode under an ice sheet (the case's quick variant, four particles through the
    # sheet): its period within 3% of the thin plate on water of finite depth, whose added mass is 19 times
    # the sheet's; the buoyancy model's period (no added mass) is 4.4 times shorter, so a coupling that lost
    # the water's inertia or the sheet's weight on it could not pass; no water particle through the sheet
    from icesph.cases.flexural_wave.case import PERIOD_TOLERANCE, fit_mode, periods

    cfg = _quick("flexural-wave")
    res = run_case(cfg, tmp_path / "run", progress=False, plots=False, log=lambda *a: None)
    ref = periods(cfg)
    fit = fit_mode(res.series)
    assert fit is not None and fit["crossings"] >= 3
    assert abs(fit["period"] / ref["water"] - 1.0) <= PERIOD_TOLERANCE, (fit, ref)
    assert abs(ref["buoyancy"] / ref["water"] - 1.0) > 10 * PERIOD_TOLERANCE
    assert fit["residual"] < 0.05, fit  # the mode is one damped oscillation, not a mixture
    assert np.max(res.series["water_leaks"]) == 0


@pytest.mark.parametrize("dim", [2, 3])
def test_a_leak_is_water_inside_the_ice_not_water_pressed_against_it(dim):
    # the leak count of every water check: a water particle among the ice's particles, past the layer of its
    # surface particles, is inside the ice; one pressed against that layer from outside, however close, is not
    # (the water is kept about a spacing off the ice's particles by its pressure, less where that is small:
    # at the waterline beside a floe it came to 0.48 dx of them)
    from icesph.builder import lattice_box
    from icesph.diagnostics import _inside_ice

    dx = 0.01
    hi = [0.1, 0.04, 0.0] if dim == 2 else [0.1, 0.1, 0.04]
    ice = lattice_box([0.0, 0.0, 0.0], hi, dx, dim)
    up = dim - 1
    left = ice[np.argmin(ice[:, 0] + 1e-3 * np.abs(ice[:, up] - 0.015))]  # on the face x = dx/2, mid-height
    centre = ice[np.argmin(np.linalg.norm(ice - ice.mean(axis=0), axis=1))]
    e = np.eye(3)[0]
    outside = [left - 0.45 * dx * e, left - 0.2 * dx * e, left - 0.02 * dx * e]  # in front of the face's particle
    inside = [left + 0.3 * dx * e, centre + 0.3 * dx * np.eye(3)[up], centre + 0.4 * dx * e]
    got = _inside_ice(ice, np.array(outside + inside), dx)
    assert got.tolist() == [False] * 3 + [True] * 3, got


@pytest.mark.slow
def test_a_floe_on_water_at_rest_stays_at_its_draft(tmp_path):
    # ice laid at its draft with the stress of its weight, water around and under it at rest: the floe's mean
    # heave stays within 2% of its draft (the check's bound: a floe laid off its draft by more heaves by more),
    # the bottom pressure is rho g d, and no water gets inside
    from icesph.cases.hydrostatic_tank.case import FLOE

    cfg = _quick("hydrostatic-tank", FLOE + ["time.end_time=1.6", "time.snapshot_interval=0.8"])
    res = run_case(cfg, tmp_path / "run", progress=False, plots=False, log=lambda *a: None)
    checks = {c.name: c for c in case_module("hydrostatic-tank").check(tmp_path / "run", res.series, cfg)}
    for name in ("floe's largest mean heave [m]", "bottom pressure [Pa]", "water particles through a wall or the floe [-]"):
        assert checks[name].passed, (name, checks[name])


def test_a_run_says_where_the_coarse_water_reaches_past_the_ice():
    # water at twice the ice's spacing reaches 2 h_w = 8 ice spacings: past a sheet four particles thick (such
    # a floe sank 3.3% below its draft in 2D, docs/results/hydrostatic_tank_coarse_floe.md), not past one of
    # eight; at equal spacing the note never shows
    from icesph.water.tank import thin_ice_note

    for spacing, ratio, reaches in ((0.01, 2, True), (0.005, 2, False), (0.01, 1, False)):
        cfg = load_case("flexural-wave", [f"numerics.spacing={spacing}", f"water.spacing_ratio={ratio}"])
        note = thin_ice_note(Simulation(cfg).model, cfg.physics.gravity)
        assert (note is not None) == reaches, (spacing, ratio, note)
        if reaches:
            assert "2 h_w = 0.08 m" in note and "(0.04 m through)" in note, note
