"""Level ice against a downward sloping structure: the breaking monitor, Croasdale's breaking term, and the
quick case, which must break the sheet."""

import math

import numpy as np
import pytest

from icesph.cases.sloping_structure import case as ss
from icesph.config import load_case
from icesph.materials import material_from_config
from icesph.run import run_case


def _monitor(nx=40, ny=4, dx=0.01):
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    x0 = np.stack([(i.ravel() + 0.5) * dx, (j.ravel() + 0.5) * dx - 0.036, np.zeros(nx * ny)], axis=1)
    mon = ss.BreakingMonitor(x0, dx, 0.0, -0.036, nx, ny, softened_strain=1.0)
    return mon, i.ravel(), j.ravel()


def test_monitor_finds_a_crack_through_the_depth_and_nothing_less():
    mon, i, j = _monitor()
    eps = np.zeros(len(i))
    assert mon.sample({"eps_p": eps}) == {"front_x0": pytest.approx(0.005), "pieces": 0.0}
    eps[(i == 15) & (j >= 1)] = 1.0  # a crack from the top down to the last row: not through
    assert mon.sample({"eps_p": eps})["front_x0"] == pytest.approx(0.005)
    eps[(i == 15) & (j == 0)] = 1.0  # now through the depth: the front moves behind the crack
    out = mon.sample({"eps_p": eps})
    assert out["front_x0"] == pytest.approx(0.165) and out["pieces"] == 1.0
    assert mon.sheet.sum() == 24 * 4 and not mon.sheet[i < 15].any()


def test_monitor_a_diagonal_crack_separates_and_crushing_moves_the_front_by_one_row_only():
    mon, i, j = _monitor()
    eps = np.zeros(len(i))
    eps[i == 20 + j] = 1.0  # a diagonal line of cracked particles: intact ones touch only at corners
    out = mon.sample({"eps_p": eps})
    assert out["pieces"] == 1.0
    assert out["front_x0"] == pytest.approx(np.mean([(20 + jj + 1.5) * 0.01 for jj in range(4)]))
    mon2, i2, j2 = _monitor()
    crushed = np.zeros(len(i2))
    crushed[(i2 == 0) & (j2 == 3)] = 1.0  # the corner at the contact crushes
    assert mon2.sample({"eps_p": crushed})["front_x0"] == pytest.approx(0.005 + 0.01 / 4)


def test_breaking_events_are_jumps_of_the_front_longer_than_the_thickness():
    cfg = load_case("sloping-structure")
    t = np.linspace(0.0, 3.0, 301)
    front = np.where(t < 1.0, 0.005, np.where(t < 2.0, 0.3, 0.55)) + 0.0025 * (t > 0.5)  # one crushing step too
    load = np.where(t < 1.0, 60 * t, np.where(t < 2.0, 30 * (t - 1.0), 20.0))
    series = {"time": t, "front_x0": front, "structure_fx": -load}
    ev = ss.breaking_events(series, cfg)
    assert [round(e["time"], 6) for e in ev] == [1.0, 2.0]
    assert ev[0]["length"] == pytest.approx(0.295) and ev[1]["length"] == pytest.approx(0.25)
    cyc = ss.cycle_loads(series, ev)
    assert cyc[0]["peak"] == pytest.approx(59.4) and cyc[0]["mean"] == pytest.approx(29.7)


def test_croasdale_breaking_term_is_the_edge_load_that_breaks_a_floating_beam():
    # Hetenyi: a semi-infinite beam on a Winkler foundation under an edge load V has its largest moment
    # M = V e^(-pi/4) sin(pi/4) / beta at beta x = pi/4; sigma_f = 6 M / h^2 gives the breaking V, and the
    # frictionless slope turns it into H = V tan(alpha). Croasdale's 0.68 is that constant, rounded.
    cfg = load_case("sloping-structure")
    mat = material_from_config(cfg.material)
    h, e, k = cfg.setup.thickness, mat.youngs_modulus, cfg.water.density * 9.81
    beta = (k / (4.0 * e * h**3 / 12.0)) ** 0.25
    v = mat.plane_strain_tensile_strength() * h * h * beta / (6.0 * math.exp(-math.pi / 4) * math.sin(math.pi / 4))
    assert ss.croasdale_breaking_load(cfg) == pytest.approx(v * math.tan(math.radians(45.0)), rel=5e-3)
    assert mat.plane_strain_tensile_strength() == pytest.approx(53.0e3, rel=1e-12)


def test_face_friction_raises_croasdale_term_by_xi_and_jamming_is_refused():
    # xi = (sin a + mu cos a) / (cos a - mu sin a): at 45 deg, mu = 0.1 makes it 1.1 / 0.9 times the
    # frictionless tan a = 1; mu tan a >= 1 would need an infinite horizontal load to push the ice down.
    base = ss.croasdale_breaking_load(load_case("sloping-structure"))
    cfg = load_case("sloping-structure", ["setup.friction_coefficient=0.1"])
    assert ss.croasdale_breaking_load(cfg) == pytest.approx(base * 1.1 / 0.9, rel=1e-12)
    from icesph.errors import CaseError
    from icesph.run import Simulation
    with pytest.raises(CaseError, match="setup.friction_coefficient = 1.0"):
        Simulation(load_case("sloping-structure", ["setup.friction_coefficient=1.0"]))


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    cfg = load_case("sloping-structure", ss.QUICK)
    res = run_case(cfg, tmp_path_factory.mktemp("slope") / "run", progress=False, log=lambda *a: None)
    return cfg, res


def test_quick_sloping_structure_breaks_the_sheet_by_bending(quick_run):
    # The quick variant must break the ice at least once. The crack is a bending crack: it starts in the top
    # row (a sheet pushed down at its edge is in tension on top), where the moment of an edge-loaded
    # floating beam stays above 90% of its largest value (0.70 to 1.62 l_c about its maximum at 1.11 l_c;
    # the crack at 0.90 l_c); the load on the structure before the break is within a factor 2 of
    # Croasdale's breaking term (module docstring).
    cfg, res = quick_run
    events = ss.breaking_events(res.series, cfg)
    assert len(events) >= 1, res.series["front_x0"][-1]
    lc = ss.characteristic(cfg)
    lo, hi = ss.elastic_band()
    assert lo <= events[0]["length"] / lc <= hi
    # measured from the face at the waterline (the paper's measure), the crack is nearer by the structure's
    # travel, less the sheet's first edge's start ahead of the face and what the contact crushed off the
    # front before the break (up to a column or two)
    travel = 0.045 * (events[0]["time"] - 0.025)
    extra = events[0]["distance"] - (events[0]["length"] - travel)
    assert 0.0 <= extra <= ss._geometry(cfg)["x_edge"] + 2 * cfg.numerics.spacing, extra
    s = res.series
    k = int(np.nonzero(s["time"] >= events[0]["time"])[0][0])
    assert s["eps_p_max_y0"][k] > ss._geometry(cfg)["bottom"] + ss._geometry(cfg)["h"] - cfg.numerics.spacing
    peak = ss.cycle_loads(s, events)[0]["peak"]
    assert 0.5 <= peak / ss.croasdale_breaking_load(cfg) <= 2.0
    assert (res.out_dir / "ice_load.png").is_file() and (res.out_dir / "plastic_strain.png").is_file()


@pytest.mark.slow
def test_face_friction_turns_the_load_by_coulombs_angle(tmp_path):
    # While the ice slides down a 45 deg face with friction mu, the face pushes along its normal and drags
    # by mu times that along it, so the horizontal to vertical load is xi = (sin a + mu cos a) /
    # (cos a - mu sin a): 1.222 at mu = 0.1 (1 without friction). Required: the median over the loading
    # before the first break (0.2 to 0.6 s) within 1% (measured: to round-off; steps where the ice sticks
    # instead give less).
    cfg = load_case("sloping-structure", ["setup.friction_coefficient=0.1", "time.end_time=0.6",
                                          "time.snapshot_interval=0.6"])
    res = run_case(cfg, tmp_path / "run", progress=False, plots=False, log=lambda *a: None)
    s = res.series
    sel = (s["time"] > 0.2) & (s["time"] <= 0.6)
    ratio = float(np.median(-s["structure_fx"][sel] / s["structure_fy"][sel]))
    assert ratio == pytest.approx(1.1 / 0.9, rel=0.01), ratio


@pytest.mark.parametrize("override, words", [
    (["water.damping_length=0.5"], "water.damping_length = 0.5: the damping zones (x < -0.3 m and x > 2.4 m) reach "
                                   "the structure and the ice sheet (-0.4 to 2.609 m)"),
    (["water.depth=0.31"], "water.depth = 0.31: the bodies reach 0.3 m below the level; expected the bottom below "
                           "them by a clearance of two water cells (a depth of at least 0.32 m)"),
    (["water.tank_x=[-0.3, 2.9]", "water.damping_length=0"], "water.tank_x = [-0.3, 2.9]: the bodies reach from "
                                                             "-0.395 to 2.644 m along x"),
])
def test_the_slope_in_water_refuses_a_tank_that_would_spoil_it_in_one_line(override, words):
    # damping where the ice bends or the structure pushes, a structure that all but touches the bottom (no
    # water flows under it), a structure inside the tank's wall: each refused before any step
    from icesph.errors import CaseError
    from icesph.run import Simulation

    with pytest.raises(CaseError) as e:
        Simulation(load_case("sloping-structure-water", override))
    assert words in str(e.value) and "\n" not in str(e.value).strip(), str(e.value)


def test_the_leak_count_takes_a_shaped_body_s_inside_from_its_shape():
    # the structure is a parallelogram shell: water just below its acute rear corner is outside (the corner
    # particle's normal is the rear face's, which the normal test read as water behind the face: 2 false
    # leaks at t = 0), water in the shell's band is inside, and so it is after the structure has moved on by
    # 5 cm with the point carried along
    from icesph.run import Simulation

    sim = Simulation(load_case("sloping-structure-water"))
    x = sim.state.particle_x.numpy().astype(float)
    nb, ns = sim.model.body_end, sim.model.solid_count
    assert sim.diagnostics.water_leaks(x) == 0

    structure = ns + np.nonzero(sim.diagnostics._body_of == [b.name for b in sim.model.bodies].index("structure"))[0]

    def leaks_with(point, shift=0.0):
        y = x.copy()
        y[structure, 0] += shift
        y[nb, :2] = point
        return sim.diagnostics.water_leaks(y)

    assert leaks_with((-0.395, -0.305)) == 0  # under the corner
    assert leaks_with((-0.15, -0.1)) == 1  # inside: at y = -0.1 the structure spans -0.2 < x < -0.1
    # moved 5 cm into the water, the structure holds the water it moved over; a point inside it where it now
    # is adds one leak to those, a point where it was (and is no more) none
    moved = leaks_with((1.5, -0.5), shift=0.05)
    assert moved > 0
    assert leaks_with((-0.10, -0.1), shift=0.05) == moved + 1 and leaks_with((-0.19, -0.1), shift=0.05) == moved
