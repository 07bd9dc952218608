"""SPH operators through the solver's kernels: SFDI exactness, artificial stress, dummy interpolation."""

import math

import numpy as np
import pytest
import warp as wp

from icesph.builder import ModelBuilder, lattice_box
from icesph.integration import Solver, SolverOptions
from icesph.materials import LinearElastic
from icesph.sph.artificial_stress import artificial_stress_func
from icesph.sph.loads import load_travel
from icesph.state import Body
from icesph.types import mat_type

#: quick, and over most kernels: make test runs these again with Warp's bounds checks (conftest.py)
pytestmark = pytest.mark.bounds

MAT = LinearElastic(density=1000.0, youngs_modulus=1e7, poisson_ratio=0.3)


def _cloud(dim, device, jitter=0.2, gradient="sfdi", bodies=False, correction=True):
    dx = 0.01
    b = ModelBuilder(dim=dim, spacing=dx, h_over_dx=1.3, material=MAT)
    hi = [0.1, 0.1, 0.1 if dim == 3 else 0.0]
    x = lattice_box([0, 0, 0], hi, dx, dim)
    rng = np.random.default_rng(3)
    x[:, :dim] += rng.uniform(-jitter, jitter, size=(len(x), dim)) * dx
    b.add_solid(x)
    if bodies:
        # the plain Eq. 9 wall: this helper tests the interpolation itself, not the contact model
        b.add_body(Body(name="wall", contact="paper"), lattice_box([0, -0.04, 0], [0.1, 0.0, hi[2]], dx, dim))
    model, v0 = b.finalize(device=device)
    solver = Solver(model, SolverOptions(velocity_gradient=gradient, kernel_correction=correction), dt=1e-6)
    return model, solver, x


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("gradient,correction", [("sfdi", False), ("sph", True)])
def test_gradient_is_exact_for_linear_velocity(dim, gradient, correction, device):
    # SFDI (paper Eq. 8, generalised) and the corrected SPH gradient fit a linear velocity field exactly on
    # any non-degenerate cloud, free surfaces included; plain SPH does not at the surface (checked, to show
    # that the test can fail).
    model, solver, x = _cloud(dim, device, gradient=gradient, correction=correction)
    a = np.array([[0.3, -1.2, 0.4], [0.7, 0.1, -0.5], [0.2, 0.9, -0.3]])
    if dim == 2:
        a[2, :] = 0.0
        a[:, 2] = 0.0
    v = x @ a.T
    s0 = model.state(v)
    solver.prime(s0, model.state())
    g = solver.grad_v.numpy()[: model.solid_count]
    assert np.max(np.abs(g - a)) < 1e-9
    model2, solver2, _ = _cloud(dim, device, gradient="sph", correction=False)
    solver2.prime(model2.state(v), model2.state())
    assert np.max(np.abs(solver2.grad_v.numpy()[: model2.solid_count] - a)) > 0.1


ART2 = artificial_stress_func(2, wp.float64)
ART3 = artificial_stress_func(3, wp.float64)


@wp.kernel
def _art(sigma: wp.array(dtype=mat_type(wp.float64)), out: wp.array(dtype=mat_type(wp.float64))):
    i = wp.tid()
    out[i] = ART2(sigma[i], wp.float64(2.0), wp.float64(0.3))


@wp.kernel
def _art3(sigma: wp.array(dtype=mat_type(wp.float64)), out: wp.array(dtype=mat_type(wp.float64))):
    i = wp.tid()
    out[i] = ART3(sigma[i], wp.float64(2.0), wp.float64(0.3))


def test_artificial_stress_from_principal_stresses(device):
    # R = Q diag(-eps s_a / rho^2 for s_a > 0) Q^T (Gray et al. 2001): compare with numpy's eigh,
    # for the 2D closed form and the 3D eigen-solver path.
    rng = np.random.default_rng(1)
    sig = rng.normal(size=(50, 3, 3))
    sig = sig + np.transpose(sig, (0, 2, 1))
    sig2 = sig.copy()
    sig2[:, 2, :2] = 0.0
    sig2[:, :2, 2] = 0.0
    for kernel, s in ((_art, sig2), (_art3, sig)):
        a = wp.array(s, dtype=mat_type(wp.float64), device=device)
        out = wp.zeros(len(s), dtype=mat_type(wp.float64), device=device)
        wp.launch(kernel, len(s), inputs=[a], outputs=[out], device=device)
        d, q = np.linalg.eigh(s)
        expected = np.einsum("nik,nk,njk->nij", q, np.where(d > 0, -0.3 * d / 4.0, 0.0), q)
        assert np.max(np.abs(out.numpy() - expected)) < 1e-6


def test_dummy_stress_interpolates_the_solid(device):
    # Eq. 9 is a Shepard average: a uniform solid stress is reproduced exactly on every dummy that has a
    # solid neighbour; dummies out of reach of the solid carry zero.
    model, solver, x = _cloud(2, device, jitter=0.0, bodies=True)
    s0 = model.state()
    sig = np.array([[1.0, 0.2, 0.0], [0.2, -3.0, 0.0], [0.0, 0.0, 0.5]]) * 1e5
    arr = s0.particle_stress.numpy()
    arr[: model.solid_count] = sig
    s0.particle_stress.assign(arr)
    s1 = solver.prime(s0, model.state())
    out = s1.particle_stress.numpy()[model.strained_count:]
    xd = model.host["x0"][model.strained_count:]
    reach = xd[:, 1] > x[:, 1].min() - 2 * model.smoothing_length + 1e-9
    assert reach.any() and (~reach).any()
    assert np.max(np.abs(out[reach] - sig)) < 1e-9 * 1e5
    assert np.all(out[~reach] == 0.0)


def test_loads_share_one_time_window():
    # The solver applies every load over one window: two loads with the same window add up (each spread over its
    # own particles by mass); a second load with another window is refused, naming both, instead of silently
    # moving the first load's window.
    b = ModelBuilder(dim=2, spacing=0.01, h_over_dx=1.3, material=MAT)
    x = lattice_box([0, 0, 0], [0.04, 0.02, 0], 0.01, 2)
    b.add_solid(x)
    left = x[:, 0] < 0.02
    b.add_load(left, (0.0, -3.0, 0.0), (0.0, 0.5))
    b.add_load(~left, (2.0, 0.0, 0.0), (0.0, 0.5))
    with pytest.raises(ValueError, match=r"0.0 <= t <= 0.7 s, but the model's loads act over 0.0 <= t <= 0.5 s"):
        b.add_load(left, (0.0, 1.0, 0.0), (0.0, 0.7))
    model, _ = b.finalize(device="cpu")
    assert model.load_window == (0.0, 0.5)
    load = model.particle_load.numpy()
    m = model.particle_mass.numpy()
    assert np.sum(m[left] * load[left, 1]) == pytest.approx(-3.0) and np.sum(m[~left] * load[~left, 0]) == pytest.approx(2.0)
    assert np.all(load[left, 0] == 0) and np.all(load[~left, 1] == 0)


@pytest.mark.parametrize("x_start,move_start,accel_time", [(0.0, 0.0, 0.0), (0.0137, 0.0, 0.0), (0.0251, 0.0, 0.0),
                                                            (0.0251, -0.05, 0.2), (-0.1463, -0.3, 0.2)])
def test_a_moving_load_carries_its_force_at_its_centre_wherever_the_strip_is(x_start, move_start, accel_time):
    # A strip three cells wide moving along x over a sheet at rest (no stress, no gravity: the first force
    # evaluation is the load alone): whatever cells its edges cut, the particles carry the whole force, and its
    # centroid is the strip's centre at t = dt (exact where the strip is a whole number of cells wide: the cells'
    # centres sample its edges' partial cells symmetrically), spread down each column by mass. Started at
    # move_start with its speed rising over accel_time, it has travelled U tau^2 / (2 T_a), then U (tau - T_a / 2).
    dx, half, speed, force = 0.01, 0.015, 0.8, -5.0
    b = ModelBuilder(dim=2, spacing=dx, h_over_dx=1.3, material=MAT)
    x = lattice_box([-0.1, 0.0, 0], [0.1, 0.03, 0], dx, 2)
    b.add_solid(x)
    b.add_moving_load(np.ones(len(x), bool), (0.0, force, 0.0), half, speed, x_start, (0.0, math.inf),
                      move_start=move_start, accel_time=accel_time)
    with pytest.raises(ValueError, match="the model's only load"):
        b.add_load(x[:, 0] < 0, (0.0, 1.0, 0.0), (0.0, math.inf))
    model, _ = b.finalize(device="cpu")
    dt = 1.0e-4
    s = Solver(model, SolverOptions(gravity=(0.0, 0.0, 0.0)), dt).prime(model.state(), model.state())
    a = s.particle_a.numpy()[: model.solid_count]
    m = model.particle_mass.numpy()[: model.solid_count]
    fy = m * a[:, 1]
    tau = dt - move_start
    if accel_time == 0.0:
        travel = tau
    elif tau < accel_time:
        travel = 0.5 * tau * tau / accel_time
    else:
        travel = tau - 0.5 * accel_time
    centre = x_start + speed * travel
    assert centre == pytest.approx(x_start + speed * float(load_travel(tau, accel_time)), abs=1e-15)
    assert np.all(a[:, 0] == 0.0) and fy.sum() == pytest.approx(force, rel=1e-12)
    assert np.sum(fy * x[:, 0]) / fy.sum() == pytest.approx(centre, abs=1e-12)
    assert np.all(fy[np.abs(x[:, 0] - centre) > half + 0.5 * dx] == 0.0)
    rows = np.unique(x[:, 1])
    assert all(np.allclose(fy[x[:, 1] == rows[0]], fy[x[:, 1] == r]) for r in rows)
    with pytest.raises(ValueError, match="at least half a spacing"):
        ModelBuilder(dim=2, spacing=dx, h_over_dx=1.3, material=MAT).add_moving_load(
            np.ones(len(x), bool), (0.0, force, 0.0), 0.4 * dx, speed, 0.0, (0.0, math.inf))
