"""Rigid bodies: shapes, prescribed motion, and the ice force on a body (Eq. 10) against a closed form."""

import math

import numpy as np
import pytest

from icesph.bodies import Box, Disc, Polygon, shape_normals, shape_particles
from icesph.builder import ModelBuilder, lattice_box
from icesph.cases.common import ForceZone
from icesph.diagnostics import Diagnostics
from icesph.integration import Solver, SolverOptions, stable_time_step
from icesph.materials import LinearElastic
from icesph.state import Body


@pytest.mark.parametrize(
    "shape,area",
    [
        (Box((0.0, 0.0, 0.0), (0.3, 0.2, 0.0)), 0.3 * 0.2),
        (Disc((0.05, -0.02, 0.0), 0.1), math.pi * 0.1**2),
        (Polygon(((0.0, 0.0), (0.4, 0.0), (0.0, 0.3))), 0.5 * 0.4 * 0.3),
    ],
)
def test_shapes_fill_their_area_and_keep_a_shell(shape, area):
    # Filled (many layers), the lattice count times dx^2 is the area to within the boundary cells
    # (perimeter * dx / 2 at most); a 3-layer shell holds no point deeper than 3 dx.
    dx = 0.005
    full = shape_particles(shape, dx, 2, layers=1000)
    assert abs(len(full) * dx * dx - area) / area < 0.05
    shell = shape_particles(shape, dx, 2, layers=3)
    assert 0 < len(shell) < len(full)
    assert np.all(shape.depth(shell, 2) < 3 * dx) and np.all(shape.depth(full, 2) > 0)


@pytest.mark.parametrize("dim", [2, 3])
def test_a_shell_for_the_water_fills_its_depth_with_coarse_layers(dim):
    # three layers at the ice's spacing, deepened to the water's reach 2 h_w = 0.16 m by layers at the water's
    # spacing (0.04 m, twice the ice's): the shell reaches the whole depth 0.06 + 3 x 0.04 = 0.18 m and no deeper,
    # its volume (each particle's spacing^dim) is the box's less its core beyond that depth to within the
    # coarse band's ragged faces (half a coarse cell on each), and the two bands share no point
    from icesph.bodies import shell_particles

    dx, dxw, reach = 0.02, 0.04, 0.16
    size = np.array([1.0, 0.6, 0.4][:dim])
    box = Box((0.0, 0.0, 0.0), tuple(size) + (0.0,) * (3 - dim))
    x, sp, depth = shell_particles(box, dx, dim, 3, reach, dxw)
    assert depth == pytest.approx(0.18) and np.all(box.depth(x, dim) < depth)
    assert set(np.unique(sp)) == {dx, dxw} and np.all(box.depth(x[sp == dx], dim) < 3 * dx)
    assert np.all(box.depth(x[sp == dxw], dim) >= 3 * dx - 1e-12)
    volume = np.sum(sp**dim)
    exact = np.prod(size) - np.prod(size - 2 * depth)
    faces = 2 * sum(np.prod(np.delete(size - 2 * d, k)) for d in (3 * dx, depth) for k in range(dim))
    assert abs(volume - exact) <= 0.5 * dxw * faces, (volume, exact)
    assert abs(volume - exact) < 0.25 * exact  # (a coarse particle given the fine volume: 1/8 of the band's)
    # without water the shell is the ice's three layers alone
    x0, sp0, depth0 = shell_particles(box, dx, dim, 3)
    assert depth0 == pytest.approx(3 * dx) and len(x0) == len(shape_particles(box, dx, dim, 3)) and np.all(sp0 == dx)


def test_each_body_particle_weighs_its_own_cell():
    # a shell with fine and coarse layers: each dummy particle's mass is the density times its own cell, so the
    # water's kernel sums (volume m / rho) see the coarse layers at eight times a fine particle's volume in 3D
    from icesph.bodies import shell_particles

    dx, dxw = 0.02, 0.04
    box = Box((0.0, 0.0, 0.0), (0.6, 0.4, 0.4))
    x, sp, _ = shell_particles(box, dx, 3, 3, 0.16, dxw)
    mat = LinearElastic(density=900.0, youngs_modulus=1e6, poisson_ratio=0.3)
    b = ModelBuilder(dim=3, spacing=dx, h_over_dx=1.3, material=mat)
    b.add_solid(lattice_box([1.0, 0.0, 0.0], [1.1, 0.1, 0.1], dx, 3))
    b.add_body(Body(name="shell"), x, shape_normals(box, x, dx, 3), spacing=sp)
    model, _ = b.finalize(device="cpu")
    mass = model.host["mass"][model.solid_count:model.body_end]
    assert np.allclose(mass, 900.0 * sp**3) and set(np.round(mass / (900.0 * dx**3), 9)) == {1.0, 8.0}


def test_motion_history_moves_the_body_exactly():
    # A body following v(t) = ramp to -V over t_r then hold: its particles must sit at x0 + u(t) with
    # u = -V (t - t_r / 2) after the ramp (the mid-step velocity integrates a linear ramp exactly).
    mat = LinearElastic(density=1000.0, youngs_modulus=1e7, poisson_ratio=0.3)
    b = ModelBuilder(dim=2, spacing=0.01, h_over_dx=1.3, material=mat)
    b.add_solid(lattice_box([0, 0, 0], [0.1, 0.1, 0], 0.01, 2))
    V, ramp = 0.5, 0.002
    body = Body(name="press", motion=((0.0, 0.0, 0.0, 0.0), (ramp, 0.0, -V, 0.0)))
    press = Box((0, 0.2, 0), (0.1, 0.23, 0))
    x = shape_particles(press, 0.01, 2, 3)
    b.add_body(body, x, shape_normals(press, x, 0.01, 2))
    model, v0 = b.finalize(device="cpu")
    dt = 1.0e-4
    solver = Solver(model, SolverOptions(), dt)
    s, o = solver.prime(model.state(v0), model.state()), model.state()
    for _ in range(50):
        solver.step(s, o)
        s, o = o, s
    t = 50 * dt
    moved = s.particle_x.numpy()[model.solid_count:] - model.host["x0"][model.solid_count:]
    np.testing.assert_allclose(moved[:, 1], -V * (t - ramp / 2), rtol=1e-10)
    assert body.displacement_at(t)[1] == pytest.approx(-V * (t - ramp / 2), rel=1e-12)


def _compress_block(device, dx, contact="frictionless"):
    """Press an elastic block (0.1 m x 0.1 m, plane strain) between a fixed floor and a press moving down;
    returns (slope of press force against press displacement over the quasi-static part [N/m per m],
    E' W / H, press and floor forces over that part)."""
    E, nu, W, H = 1.0e7, 0.3, 0.1, 0.1
    mat = LinearElastic(density=1000.0, youngs_modulus=E, poisson_ratio=nu)
    b = ModelBuilder(dim=2, spacing=dx, h_over_dx=1.3, material=mat)
    b.add_solid(lattice_box([0, 0, 0], [W, H, 0], dx, 2))
    floor = Box((-0.02, -3 * dx, 0), (W + 0.02, 0, 0))
    x = shape_particles(floor, dx, 2, 3)
    b.add_body(Body(name="floor", contact=contact), x, shape_normals(floor, x, dx, 2))
    V, ramp = 0.02, 0.01
    press = Box((-0.02, H, 0), (W + 0.02, H + 3 * dx, 0))
    x = shape_particles(press, dx, 2, 3)
    b.add_body(Body(name="press", motion=((0.0, 0.0, 0.0, 0.0), (ramp, 0.0, -V, 0.0)), contact=contact), x,
               shape_normals(press, x, dx, 2))
    model, v0 = b.finalize(device=device)
    opts = SolverOptions()
    dt = stable_time_step(model, opts.cfl)
    solver = Solver(model, opts, dt)
    # the press in its two halves, left and right of the block's centre line
    halves = [ForceZone(name, "press", lambda x0, n, side=side: side * (x0[:, 0] - 0.5 * W) > 0)
              for name, side in (("left", -1), ("right", 1))]
    diag = Diagnostics(model, [], solver.body_impulse, force_zones=halves)
    assert diag.columns()[-12:] == ["floor_fx", "floor_fy", "floor_ux", "floor_uy",
                                    "press_fx", "press_fy", "press_ux", "press_uy",
                                    "left_fx", "left_fy", "right_fx", "right_fy"]
    assert len(diag._zone_index[0]) == len(diag._zone_index[1]) == np.sum(model.host["body"] == 1) // 2
    s, o = solver.prime(model.state(v0), model.state()), model.state()
    every = int(0.001 / dt)
    rows = []
    for k in range(1, int(0.056 / dt) + 1):
        solver.step(s, o)
        s, o = o, s
        if k % every == 0:
            r = diag.sample(s, k * dt)
            rows.append((k * dt, r["press_fy"], r["floor_fy"], r["press_uy"], r["press_fx"], r["left_fy"],
                         r["right_fy"]))
    assert solver.check() == 0
    t, f_press, f_floor, u, f_x, f_left, f_right = np.array(rows).T
    late = t > 0.03
    slope = np.polyfit(-u[late], f_press[late], 1)[0]
    return slope, E / (1 - nu**2) * W / H, f_press[late], f_floor[late], f_x[late], f_left[late], f_right[late]


def test_compressed_block_loads_the_plates_by_the_plane_strain_modulus(device):
    # Free slip at both plates: uniaxial stress in the plane, F / W = E' eps with E' = E / (1 - nu^2).
    # The interface between ice and body particles adds a compliance of about one spacing to the block's
    # height, so the slope converges at first order: measured -4.4% at dx = H/20, -1.5% at H/40. Required:
    # within 2.5% at H/40 and the error shrinking by at least 1.5x with the spacing halved. A plane-stress
    # modulus is 10% off; stuck (no-slip) plates are 22% stiffer; the paper's plain Eq. 9 coupling moves
    # away from E' as dx shrinks (+1.3%, +3.7%: the copied tangential stress grips the block's
    # corners). The floor carries the press force back (action and reaction within 1%), and there is no
    # tangential force.
    slope_c, expected, *_ = _compress_block(device, 0.005)
    slope, expected, f_press, f_floor, f_x, f_left, f_right = _compress_block(device, 0.0025)
    err_c, err = abs(slope_c - expected) / expected, abs(slope - expected) / expected
    assert err < 0.025 and err_c / err > 1.5, (err_c, err)
    np.testing.assert_allclose(f_floor, -f_press, rtol=0.01)
    assert np.max(np.abs(f_x)) < 1e-9 * np.max(np.abs(f_press))
    # Force zones (the press's two halves): they add up to the press's force (the same impulses, summed in
    # another order), and by symmetry each carries half of it
    np.testing.assert_allclose(f_left + f_right, f_press, rtol=1e-9)
    np.testing.assert_allclose(f_left, 0.5 * f_press, rtol=1e-3)


def test_contact_neither_makes_nor_destroys_energy():
    # Quasi-static three-point bending of an elastic beam (the shipped case at its quick resolution, elastic):
    # the strain plus kinetic energy of the ice can only fall short of the work the upper bearing does on it
    # (the mean force over each output interval times the bearing's travel in it) by what the viscosity and
    # XSPH take. Measured: 0.944 of the work (0.949 without viscosity). Required: between 0.9 and 1.02. A
    # contact whose forces and strains are not conjugate makes energy: clipping the pulling pairs without the
    # matching velocity gradient gave 1.3; the Gray artificial stress at eps = 0.3 gives 1.029 here (and 10
    # at H/16, where it broke the beam along its neutral axis).
    from icesph.cases.three_point_bending import case as tpb
    from icesph.config.loader import apply_overrides, parse_case, read_case_table
    from icesph.run import Simulation

    table, _ = read_case_table("three-point-bending")
    table = apply_overrides(table, tpb.QUICK + ["time.end_time=0.012"])
    table["material"] = {k: table["material"][k] for k in ("density", "youngs_modulus", "poisson_ratio")}
    table["material"]["model"] = "elastic"
    sim = Simulation(parse_case(table))
    every = int(round(0.0005 / sim.dt))
    work, u_prev = 0.0, 0.0
    while sim.time < 0.012:
        sim.advance(every)
        row = sim.diagnostics.sample(sim.state, sim.time)
        work += row["load_fy"] * (u_prev - row["load_uy"])
        u_prev = row["load_uy"]
    energy = row["strain_energy"] + row["kinetic_energy"]
    assert work > 0.2  # J per metre: the beam is really loaded (about 2.6 kN/m at the end)
    assert 0.9 <= energy / work <= 1.02, (energy, work)


def test_frictionless_body_without_normals_is_refused():
    mat = LinearElastic(density=1000.0, youngs_modulus=1e7, poisson_ratio=0.3)
    b = ModelBuilder(dim=2, spacing=0.01, h_over_dx=1.3, material=mat)
    with pytest.raises(ValueError, match="needs the surface normals"):
        b.add_body(Body(name="wall"), lattice_box([0, 0, 0], [0.1, 0.03, 0], 0.01, 2))


@pytest.mark.parametrize("normal,limit", [("body", None), ("ice", 0.03)])
def test_rollers_push_along_the_beams_normal_with_the_ice_normal(tmp_path, normal, limit):
    # The quick three-point bend in its elastic phase (to 0.01 s). A frictionless roller can push on the flat
    # bottom of the beam only along the beam's normal, tilted by the beam's slope at the support (under 1e-3
    # rad here), so the support's horizontal force is a tiny share of its vertical one. With the body's own
    # normals at its dummy particles the contact spreads over about 2h of the roller's arc, the normals there
    # turn by up to 13 deg, and the supports push the beam inwards by a third of their vertical load (an arch,
    # which stiffens the bend); with the ice surface's normal (numerics.contact_normal = "ice") they may not
    # exceed 3%.
    from icesph.cases.registry import case_module
    from icesph.config import load_case
    from icesph.run import run_case

    cfg = load_case("three-point-bending", list(case_module("three-point-bending").QUICK) + [
        "time.end_time=0.01", f'numerics.contact_normal="{normal}"'])
    s = run_case(cfg, tmp_path / "run", progress=False, plots=False, log=lambda *a: None).series
    late = s["time"] > 0.005
    ratio = np.abs(s["support_left_fx"][late] / s["support_left_fy"][late])
    if limit is None:
        assert ratio.min() > 0.2, ratio.min()  # the arch the ice normal removes
    else:
        assert ratio.max() < limit, ratio.max()
