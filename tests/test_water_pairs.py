"""The water's pair terms through the solver's own kernels, against sums written out here by hand.

* density diffusion (delta-SPH, Fourtakas et al. 2019): one particle of a lattice at rest a little denser than
  the others relaxes at 2 delta h c0 sum_j V_j (rho_j - rho_i) (-W'_ij / r_ij);
* its hydrostatic part: water at rest at the hydrostatic density has no density rate inside (with the part
  left in, the plain Molteni-Colagrossi term, it would have one, which the test computes too);
* the renormalised form (Antuono et al. 2010): the rate of a block's particles, inside, at its edge and at its
  corner (where the kernel is cut off, as the ice cuts it), against the sums with the renormalised gradients
  written out here; for a density linear in space it vanishes everywhere, where Fourtakas' form does not at
  the edge;
* the pressure force of a water particle: -sum_j V_i V_j (P_i + P_j) grad W / m_i + g, walls included, a wall
  particle w taking the pressure of Adami, Hu & Adams (2012) in each pair, p_i + rho_i g.(x_w - x_i);
* ice and water exchange momentum equally and oppositely: without walls and gravity the total force on a block
  of ice pressed against a block of water at another pressure is zero, while each block's is not.

The Wendland C2 kernel is written out here independently of :mod:`icesph.sph.kernel_function`.
"""

import math

import numpy as np
import pytest

from icesph.builder import ModelBuilder, lattice_box
from icesph.integration import Solver, SolverOptions
from icesph.integration.solver import FluidOptions
from icesph.materials import LinearElastic, WeaklyCompressibleFluid
from icesph.state import Body

#: quick, and over most kernels: make test runs these again with Warp's bounds checks (conftest.py)
pytestmark = pytest.mark.bounds

DX, HW = 0.01, 2.0  # the water's spacing and h / dx
C0, RHO0, DELTA = 20.0, 1000.0, 0.1


def _w(r, h, dim):
    q = np.asarray(r, float) / h
    a = 7.0 / (4.0 * math.pi * h * h) if dim == 2 else 21.0 / (16.0 * math.pi * h**3)
    return a * np.where(q < 2, (1 - q / 2) ** 4 * (2 * q + 1), 0.0)


def _dwdr(r, h, dim):
    q = np.asarray(r, float) / h
    a = 7.0 / (4.0 * math.pi * h * h) if dim == 2 else 21.0 / (16.0 * math.pi * h**3)
    return a / h * np.where(q < 2, -5.0 * q * (1 - q / 2) ** 3, 0.0)


def _fluid(alpha=0.0, delta=DELTA, form="fourtakas"):
    return WeaklyCompressibleFluid(density=RHO0, sound_speed=C0, viscosity_alpha=alpha, diffusion=delta,
                                   diffusion_form=form)


def _solver(builder, gravity, dt, device="cpu"):
    model, v0 = builder.finalize(device=device)
    solver = Solver(model, SolverOptions(gravity=gravity, fluid=FluidOptions(), viscosity_alpha=0.0, viscosity_beta=0.0), dt)
    first = model.state(v0)
    return model, solver, solver.prime(first, model.state(like=first)), first


def _builder(dim=2, material=None):
    return ModelBuilder(dim=dim, spacing=DX, h_over_dx=1.3, material=material)


def test_density_diffusion_of_one_denser_particle_by_hand(device):
    x = lattice_box([0, 0, 0], [0.2, 0.2, 0], DX, 2)
    rho = np.full(len(x), RHO0)
    centre = int(np.argmin(np.linalg.norm(x - [0.105, 0.105, 0], axis=1)))
    rho[centre] += 0.5
    b = _builder()
    b.add_water(x, rho, material=_fluid(), spacing=DX, h_over_dx=HW, kernel="wendland-c2")
    dt = 1.0e-7  # the velocity the pressure gives in half a step hardly moves the density
    model, solver, s, o = _solver(b, (0.0, 0.0, 0.0), dt, device)
    solver.step(s, o)
    rate = (o.particle_rho.numpy() - s.particle_rho.numpy()) / dt
    h = HW * DX
    for i in (centre, centre + 1):
        r = np.linalg.norm(x - x[i], axis=1)
        near = (r > 0) & (r < 2 * h)
        vol = DX * DX  # m / rho: the masses were rho V
        expected = 2 * DELTA * h * C0 * np.sum((rho[near] - rho[i]) * (-_dwdr(r[near], h, 2)) / r[near]) * vol
        assert rate[i] == pytest.approx(expected, rel=1e-3), i
    assert rate[centre] < -1.0  # the term acts (relaxes the denser particle), so the bound above has teeth


def test_the_diffusion_leaves_water_at_rest_at_its_hydrostatic_density(device):
    # rho = rho0 (1 + g (level - z) / c0^2): the dynamic part of every pair's density difference is zero. With the
    # hydrostatic part left in, rho_i would change at 2 delta h c0 sum V (rho_j - rho_i) (-W'/r) (computed here)
    g, level = 9.81, 0.2
    x = lattice_box([0, 0, 0], [0.2, 0.2, 0], DX, 2)
    rho = RHO0 * (1 + g * (level - x[:, 1]) / C0**2)
    b = _builder()
    b.add_water(x, rho, material=_fluid(), spacing=DX, h_over_dx=HW, kernel="wendland-c2")
    dt = 1.0e-7
    model, solver, s, o = _solver(b, (0.0, -g, 0.0), dt, device)
    solver.step(s, o)
    rate = (o.particle_rho.numpy() - s.particle_rho.numpy()) / dt
    h = HW * DX
    # at the free surface the neighbours lie on one side: there the hydrostatic part of the plain term stays
    top = np.nonzero((x[:, 1] > 0.2 - DX) & (np.abs(x[:, 0] - 0.105) < 1e-9))[0][0]
    r = np.linalg.norm(x - x[top], axis=1)
    near = (r > 0) & (r < 2 * h)
    plain = 2 * DELTA * h * C0 * np.sum((rho[near] - rho[top]) * (-_dwdr(r[near], h, 2)) / r[near]) * DX * DX
    assert abs(plain) > 1.0
    # away from the block's free sides and bottom (whose pressure sets them moving within the step)
    centre = (np.abs(x[:, 0] - 0.105) < 2 * h) & (x[:, 1] > 2 * h)
    assert np.abs(rate[centre]).max() < 1e-3 * abs(plain)


def _renormalised_rates(x, rho, vol, h):
    """2 delta h c0 sum_j V_j psi_ji (-W'_ij / r_ij) at every particle of the block x (water only), psi_ji =
    rho_j - rho_i - (G_i + G_j).x_ji / 2, G the renormalised density gradient (det A < 0.01: the plain sum)."""
    n = len(x)
    grads = np.zeros((n, 3))
    for i in range(n):
        d = x - x[i]  # x_ji
        r = np.linalg.norm(d, axis=1)
        near = (r > 0) & (r < 2 * h)
        gw = (_dwdr(r[near], h, 2) / r[near])[:, None] * -d[near]  # grad_i W_ij
        a = np.einsum("k,ka,kb->ab", vol[near], gw, d[near])
        a[2, 2] = 1.0
        total = np.sum((vol[near] * (rho[near] - rho[i]))[:, None] * gw, axis=0)
        grads[i] = np.linalg.solve(a, total) if np.linalg.det(a) > 0.01 else total
    rates = np.zeros(n)
    for i in range(n):
        d = x - x[i]
        r = np.linalg.norm(d, axis=1)
        near = (r > 0) & (r < 2 * h)
        psi = rho[near] - rho[i] - 0.5 * np.sum((grads[i] + grads[near]) * d[near], axis=1)
        rates[i] = 2 * DELTA * h * C0 * np.sum(vol[near] * psi * (-_dwdr(r[near], h, 2)) / r[near])
    return rates


def _diffusion_rates(device, rho_of, form):
    x = lattice_box([0, 0, 0], [0.2, 0.2, 0], DX, 2)
    rho = rho_of(x)
    b = _builder()
    b.add_water(x, rho, material=_fluid(form=form), spacing=DX, h_over_dx=HW, kernel="wendland-c2")
    dt = 1.0e-9  # the pressure's velocity after half a step changes the density a thousandth as fast
    model, solver, s, o = _solver(b, (0.0, 0.0, 0.0), dt, device)
    solver.step(s, o)
    return x, rho, (o.particle_rho.numpy() - s.particle_rho.numpy()) / dt


def test_the_renormalised_diffusion_by_hand_inside_at_the_edge_and_at_the_corner(device):
    # a density with linear, cubic and quartic parts: the renormalised form is exact to second order (linear
    # and quadratic parts drop out of psi); the cubic part diffuses where the kernel is cut off, the quartic
    # one everywhere
    def rho_of(x):
        return RHO0 + 20.0 * x[:, 0] - 10.0 * x[:, 1] + 2.0e4 * (x[:, 0] - 0.1) ** 3 + 2.0e5 * (x[:, 0] - 0.1) ** 4

    x, rho, rate = _diffusion_rates(device, rho_of, "renormalised")
    expected = _renormalised_rates(x, rho, np.full(len(x), DX * DX), HW * DX)
    picks = {"inside": [0.105, 0.105], "edge": [0.005, 0.105], "corner": [0.005, 0.005]}
    for where, at in picks.items():
        i = int(np.argmin(np.linalg.norm(x[:, :2] - at, axis=1)))
        assert rate[i] == pytest.approx(expected[i], rel=2e-3, abs=1e-3), where
    inside = int(np.argmin(np.linalg.norm(x[:, :2] - picks["inside"], axis=1)))
    edge = int(np.argmin(np.linalg.norm(x[:, :2] - picks["edge"], axis=1)))
    assert min(abs(expected[inside]), abs(expected[edge])) > 1.0  # the term acts: the bounds above have teeth


def test_the_renormalised_diffusion_leaves_a_linear_density_alone_where_the_kernel_is_cut_off(device):
    # a density linear in space (a wave's under a sheet, locally): no rate anywhere with the renormalised form;
    # Fourtakas' form (no gravity here, so its hydrostatic part is nil) moves mass at the block's edge
    def rho_of(x):
        return RHO0 + 50.0 * x[:, 0] + 30.0 * x[:, 1]

    x, _, renormalised = _diffusion_rates(device, rho_of, "renormalised")
    _, _, fourtakas = _diffusion_rates(device, rho_of, "fourtakas")
    edge = x[:, 0] < 2 * HW * DX
    assert np.abs(fourtakas[edge]).max() > 1.0
    assert np.abs(renormalised).max() < 1e-2 * np.abs(fourtakas[edge]).max()


def _water_on_a_floor(device, gravity=9.81):
    level = 0.2
    x = lattice_box([0, 0, 0], [0.2, level, 0], DX, 2)
    rho = RHO0 * (1 + gravity * (level - x[:, 1]) / C0**2)
    floor = lattice_box([-0.05, -0.05, 0], [0.25, 0.0, 0], DX, 2)
    b = _builder()
    b.add_body(Body(name="floor"), floor, np.tile([0.0, 1.0, 0.0], (len(floor), 1)))
    b.add_water(x, rho, material=_fluid(), spacing=DX, h_over_dx=HW, kernel="wendland-c2")
    model, solver, s, _ = _solver(b, (0.0, -gravity, 0.0), 1e-5, device)
    return model, solver, s, x, rho, floor


def test_the_pressure_force_of_a_water_particle_by_hand(device):
    g = 9.81
    model, solver, s, x, rho, floor = _water_on_a_floor(device, g)
    nb = model.body_end
    a = s.particle_a.numpy()[nb:]
    mass = model.particle_mass.numpy()
    h = HW * DX
    p = C0**2 * (rho - RHO0)
    allx = np.concatenate([floor, x])
    allv = np.concatenate([np.full(len(floor), DX * DX), mass[nb:] / rho])
    for i in (int(np.argmin(np.linalg.norm(x - [0.105, 0.005, 0], axis=1))),
              int(np.argmin(np.linalg.norm(x - [0.105, 0.105, 0], axis=1)))):
        d = x[i] - allx
        r = np.linalg.norm(d, axis=1)
        near = (r > 0) & (r < 2 * h)
        grad = (_dwdr(r[near], h, 2) / r[near])[:, None] * d[near]
        vi = mass[nb + i] / rho[i]
        # a floor particle w's pressure in the pair (Adami et al. 2012, pair by pair): p_i + rho_i g.(x_w - x_i)
        pw = p[i] + rho[i] * (-g) * (floor[:, 1] - x[i, 1])
        allp = np.concatenate([pw, p])
        force = -np.sum((vi * allv[near] * (p[i] + allp[near]))[:, None] * grad, axis=0)
        expected = force / mass[nb + i] + np.array([0.0, -g, 0.0])
        assert a[i] == pytest.approx(expected, abs=1e-6 * g), i
    # water at rest on its floor: the pressure gradient carries the weight inside and at the floor (to the
    # lattice's error; the block's sides are free)
    centre = (np.abs(x[:, 0] - 0.105) < 0.03) & (x[:, 1] < 0.2 - 2 * HW * DX)
    assert np.abs(a[centre, 1]).max() < 0.02 * g


def test_ice_and_water_exchange_momentum_equally_and_oppositely(device):
    ice = LinearElastic(density=900.0, youngs_modulus=1e6, poisson_ratio=0.3)
    xi = lattice_box([0.0, 0.1, 0], [0.2, 0.15, 0], DX, 2)
    xw = lattice_box([0.0, 0.0, 0], [0.2, 0.1, 0], DX, 2)
    b = _builder(material=ice)
    b.add_solid(xi)
    b.add_water(xw, RHO0 + 2.0, material=_fluid(alpha=0.1), spacing=DX, h_over_dx=HW, kernel="wendland-c2")
    model, solver, s, _ = _solver(b, (0.0, 0.0, 0.0), 1e-5, device)
    a = s.particle_a.numpy()
    m = model.particle_mass.numpy()
    ns = model.solid_count
    on_ice = np.sum(m[:ns, None] * a[:ns], axis=0)
    on_water = np.sum(m[ns:, None] * a[ns:], axis=0)
    assert on_ice[1] > 10.0  # the water at 800 Pa pushes the ice up
    assert np.abs(on_ice + on_water).max() < 1e-9 * abs(on_ice[1])


def test_water_coarser_than_the_ice_is_held_off_it_by_the_interface_core(device):
    # water at twice the ice's spacing: a water particle lifted to within the core radius of the ice's
    # particles (0.6 of the mean spacing) is pushed back by K (1 - r/r0)^2 from each, K = 0.1 rho_w c0^2 dx_s,
    # on top of the pressure pair term at the water's kernel (no gravity: every pressure is the water's 800 Pa,
    # the ice's in each pair too); the ice takes the same forces back, so the total is still zero
    from icesph.sph.fluid import CORE_FORCE, CORE_RADIUS

    ice = LinearElastic(density=900.0, youngs_modulus=1e6, poisson_ratio=0.3)
    xi = lattice_box([0.0, 0.1, 0], [0.2, 0.15, 0], DX, 2)
    xw = lattice_box([0.0, 0.0, 0], [0.2, 0.1, 0], 2 * DX, 2)
    lifted = int(np.argmin(np.linalg.norm(xw - [0.11, 0.09, 0], axis=1)))
    xw[lifted, 1] += DX  # 5 mm below the ice's first row, 7.1 mm from its two nearest particles
    b = _builder(material=ice)
    b.add_solid(xi)
    b.add_water(xw, RHO0 + 2.0, material=_fluid(), spacing=2 * DX, h_over_dx=HW, kernel="wendland-c2")
    model, solver, s, _ = _solver(b, (0.0, 0.0, 0.0), 1e-5, device)
    a = s.particle_a.numpy()
    m = model.particle_mass.numpy()
    ns = model.solid_count
    p = C0**2 * 2.0
    h = HW * 2 * DX
    allx = np.concatenate([xi, xw])
    allv = np.concatenate([np.full(len(xi), DX * DX), np.full(len(xw), (2 * DX) ** 2)])
    d = xw[lifted] - allx
    r = np.linalg.norm(d, axis=1)
    near = (r > 0) & (r < 2 * h)
    grad = (_dwdr(r[near], h, 2) / r[near])[:, None] * d[near]
    vi = (2 * DX) ** 2
    force = -np.sum((vi * allv[near] * 2 * p)[:, None] * grad, axis=0)
    r0 = CORE_RADIUS * 0.5 * (DX + 2 * DX)
    k = CORE_FORCE * RHO0 * C0**2 * DX
    core = (np.arange(len(allx)) < len(xi)) & (r < r0)
    assert core.sum() == 2
    force += np.sum((k * (1 - r[core] / r0) ** 2 / r[core])[:, None] * d[core], axis=0)
    # the block (5 particles, 0.05 m) is thinner than the water's kernel (2 h_w = 0.08 m): above each particle
    # of its top face, ghosts at dx, 2 dx, ... 8 dx of its volume fill the kernel as thicker ice would, at the
    # pressure a solid particle there shows the water (here 2 p: no gravity); those in reach are all above
    # the face's inner columns, whose normal is straight up, and the lifted particle lies within a column
    assert force[1] < 0.0  # pushed back down, away from the ice
    assert a[ns + lifted] == pytest.approx(force / m[ns + lifted], rel=1e-5, abs=1e-9)
    on_ice = np.sum(m[:ns, None] * a[:ns], axis=0)
    on_water = np.sum(m[ns:, None] * a[ns:], axis=0)
    assert np.abs(on_ice + on_water).max() < 1e-9 * abs(on_ice[1])


def _columns(xw_i, xi, h, rho_w, p_w, g):
    """The far face's columns above the top face (y = max) of an ice block below water particle ``xw_i``, every
    column's normal straight up: (G, f / V_w), summed over the columns, G = (V_k / dx) W(|x_w - x_s|) n, x_s the
    face above column k, f / V_w = -(V_k / dx) int_0^inf (p_w + P(t)) (-dW/dt) dt n, P(t) the pressure a solid
    particle at x_s + t n shows the water; the integral on a fine grid (the solver takes W's integral along the
    column by three Gauss points, which differ from it by less than the tests' tolerances here)."""
    top = xi[:, 1].max()
    n = np.array([0.0, 1.0, 0.0])
    t = np.linspace(0.0, 2 * h, 20001)
    grad, push = np.zeros(3), np.zeros(3)
    for xk in np.unique(np.round(xi[:, 0], 6)):
        xs = np.array([xk, top + 0.5 * DX, 0.0])
        r0 = np.linalg.norm(xw_i - xs)
        if r0 >= 2 * h:
            continue
        grad += DX * _w(r0, h, 2) * n  # V_k / dx = dx in 2D
        pts = xs + t[:, None] * n
        wt = _w(np.linalg.norm(xw_i - pts, axis=1), h, 2)
        pressure = p_w + p_w + rho_w * (-g) * (pts[:, 1] - xw_i[1])
        dwdt = np.gradient(wt, t)
        push += -DX * max(np.trapezoid(pressure * (-dwdt), t), 0.0) * n
    return grad, push


G = 9.81


def _floe_on_coarse_water(device, x_lo, x_hi):
    """A block of ice from x_lo to x_hi, 0.02 m thick (y 0.1 to 0.12), on water 0.2 m wide and 0.1 m deep at
    twice its spacing, 2 kg/m^3 over rho0 (800 Pa), with gravity: (xi, xw, model, accelerations at t = 0)."""
    ice = LinearElastic(density=900.0, youngs_modulus=1e6, poisson_ratio=0.3)
    xi = lattice_box([x_lo, 0.1, 0], [x_hi, 0.12, 0], DX, 2)
    xw = lattice_box([0.0, 0.0, 0], [0.2, 0.1, 0], 2 * DX, 2)
    b = _builder(material=ice)
    b.add_solid(xi)
    b.add_water(xw, RHO0 + 2.0, material=_fluid(), spacing=2 * DX, h_over_dx=HW, kernel="wendland-c2")
    model, solver, s, _ = _solver(b, (0.0, -G, 0.0), 1e-5, device)
    return xi, xw, model, s.particle_a.numpy()


def _pair_force(xw_i, xi, xw):
    """The pressure pair force on the water particle at ``xw_i`` of :func:`_floe_on_coarse_water` from the ice
    (at Adami's pressure, p_i + rho_i g.(x_w - x_i)) and the water, by hand."""
    p, rho, h, vi = C0**2 * 2.0, RHO0 + 2.0, HW * 2 * DX, (2 * DX) ** 2
    force = np.zeros(3)
    for xs, vols in ((xi, DX * DX), (xw, vi)):
        d = xw_i - xs
        r = np.linalg.norm(d, axis=1)
        near = (r > 0) & (r < 2 * h)
        grad = (_dwdr(r[near], h, 2) / r[near])[:, None] * d[near]
        pj = np.full(near.sum(), p)
        if xs is xi:
            pj = p + rho * (-G) * (xs[near, 1] - xw_i[1])
        force += -np.sum((vi * vols * (p + pj))[:, None] * grad, axis=0)
    return force


def test_the_far_face_above_ice_thinner_than_the_water_s_kernel_pushes_the_water_under_it(device):
    # a block of ice 0.02 m thick on water at twice its spacing, whose kernel reaches 0.08 m, past the block's
    # top: a water particle under it takes, besides the pair terms, the push of the ice that is not there, as
    # columns above the top face's particles (module text of icesph.sph.fluid, the far face); the ice takes the
    # same forces back. The columns in reach are all the face's inner ones, whose normal is straight up, and the
    # particle lies under a column (its cover is whole)
    xi, xw, model, a = _floe_on_coarse_water(device, 0.0, 0.2)
    assert np.isclose(xi[:, 1].max(), 0.115)
    m = model.particle_mass.numpy()
    ns = model.solid_count
    i = int(np.argmin(np.linalg.norm(xw - [0.11, 0.09, 0], axis=1)))
    pairs = _pair_force(xw[i], xi, xw)
    push = (2 * DX) ** 2 * _columns(xw[i], xi, HW * 2 * DX, RHO0 + 2.0, C0**2 * 2.0, G)[1]
    # the far face pushes it down, by 1% of the whole pair force and more (a hundred times the tolerance below)
    assert push[1] < -0.01 * np.linalg.norm(pairs + push)
    assert a[ns + i] == pytest.approx((pairs + push) / m[ns + i] + [0.0, -G, 0.0], rel=1e-4, abs=1e-9)
    on_ice = np.sum(m[:ns, None] * a[:ns], axis=0) - m[:ns].sum() * np.array([0.0, -G, 0.0])
    on_water = np.sum(m[ns:, None] * a[ns:], axis=0) - m[ns:].sum() * np.array([0.0, -G, 0.0])
    assert np.abs(on_ice + on_water).max() < 1e-9 * abs(on_ice[1])


def test_the_water_beside_a_thin_floe_takes_no_push_of_its_far_face(device):
    # the far face's columns act on the water under the face only: a water particle beside a floe 0.08 m wide,
    # 0.05 m past its last column and below its top, within the water's kernel of the columns near the floe's
    # end, takes the pair terms alone (its kernel reaches over the floe through the air of its own surface)
    xi, xw, model, a = _floe_on_coarse_water(device, 0.06, 0.14)
    m = model.particle_mass.numpy()
    ns = model.solid_count
    i = int(np.argmin(np.linalg.norm(xw - [0.19, 0.09, 0], axis=1)))
    face = np.array([[xk, xi[:, 1].max() + 0.5 * DX, 0.0] for xk in np.unique(np.round(xi[:, 0], 6))])
    # the two columns at the floe's end are in reach
    assert np.linalg.norm(face[-2:] - xw[i], axis=1).max() < 2 * HW * 2 * DX
    assert a[ns + i] == pytest.approx(_pair_force(xw[i], xi, xw) / m[ns + i] + [0.0, -G, 0.0], rel=1e-5, abs=1e-9)


def test_the_far_face_above_ice_thinner_than_the_water_s_kernel_enters_its_density_rate(device):
    # a block of ice 0.02 m thick moving down at 0.1 m/s onto water at rest at twice its spacing, whose kernel
    # reaches 0.08 m: a water particle's density rate is rho_i sum_j V_j (v_i - v_j).grad W_ij over the ice
    # plus rho_i (v_i - v_k).G over the far face's columns, each moving with its particle, so that the far
    # face's push (the test above) does the work the density accounts for
    ice = LinearElastic(density=900.0, youngs_modulus=1e6, poisson_ratio=0.3)
    xi = lattice_box([0.0, 0.1, 0], [0.2, 0.12, 0], DX, 2)
    xw = lattice_box([0.0, 0.0, 0], [0.2, 0.1, 0], 2 * DX, 2)
    u = np.array([0.0, -0.1, 0.0])
    b = _builder(material=ice)
    b.add_solid(xi, velocity=u)
    b.add_water(xw, RHO0, material=_fluid(delta=0.0), spacing=2 * DX, h_over_dx=HW, kernel="wendland-c2")
    dt = 1.0e-7
    model, solver, s, o = _solver(b, (0.0, -9.81, 0.0), dt, device)
    solver.step(s, o)
    ns = model.solid_count
    rate = (o.particle_rho.numpy()[ns:] - s.particle_rho.numpy()[ns:]) / dt
    h = HW * 2 * DX
    i = int(np.argmin(np.linalg.norm(xw - [0.11, 0.09, 0], axis=1)))
    d = xw[i] - xi
    r = np.linalg.norm(d, axis=1)
    near = (r > 0) & (r < 2 * h)
    grad = (_dwdr(r[near], h, 2) / r[near])[:, None] * d[near]
    ice_part = RHO0 * DX * DX * np.sum(grad @ (-u))
    column_part = RHO0 * _columns(xw[i], xi, h, RHO0, 0.0, 9.81)[0] @ (-u)
    # the ice coming down compresses the water; the columns' part is 1% of it and more, ten times the tolerance
    assert column_part > 0.01 * ice_part > 0.0
    assert rate[i] == pytest.approx(ice_part + column_part, rel=1e-3)


def test_water_at_the_ice_s_spacing_is_held_off_the_ice_by_the_core_but_not_off_a_wall(device):
    # equal spacings: a water particle lifted to within the core radius (0.6 of the spacing) of an ice particle
    # is pushed back by K (1 - r/r0)^2, K = 0.1 rho_w c0^2 dx, on top of the pressure pair term (where water on
    # top of a floe lies at no pressure, nothing else holds it out of the ice); one lowered as near a floor
    # particle takes the pressure pair term alone (the wall condition holds the water off walls and hulls)
    from icesph.sph.fluid import CORE_FORCE, CORE_RADIUS

    ice = LinearElastic(density=900.0, youngs_modulus=1e6, poisson_ratio=0.3)
    xi = lattice_box([0.0, 0.1, 0], [0.2, 0.15, 0], DX, 2)
    xw = lattice_box([0.0, 0.0, 0], [0.2, 0.1, 0], DX, 2)
    floor = lattice_box([0.0, -DX, 0], [0.2, 0.0, 0], DX, 2)
    up = int(np.argmin(np.linalg.norm(xw - [0.105, 0.095, 0], axis=1)))
    down = int(np.argmin(np.linalg.norm(xw - [0.065, 0.005, 0], axis=1)))
    xw[up, 1] += 0.55 * DX  # 0.45 dx below the ice particle above it
    xw[down, 1] -= 0.55 * DX  # 0.45 dx above the floor particle below it
    b = _builder(material=ice)
    b.add_solid(xi)
    b.add_body(Body(name="floor"), floor, np.tile([0.0, 1.0, 0.0], (len(floor), 1)))
    b.add_water(xw, RHO0 + 2.0, material=_fluid(), spacing=DX, h_over_dx=HW, kernel="wendland-c2")
    model, solver, s, _ = _solver(b, (0.0, 0.0, 0.0), 1e-5, device)
    a = s.particle_a.numpy()
    m = model.particle_mass.numpy()
    nb = model.body_end
    p = C0**2 * 2.0  # no gravity: every pressure is the water's, the ice's and the floor's in each pair too
    h = HW * DX
    allx = np.concatenate([xi, floor, xw])
    vol = DX * DX
    r0 = CORE_RADIUS * DX
    k = CORE_FORCE * RHO0 * C0**2 * DX
    for i, cored in ((up, 1), (down, 0)):
        d = xw[i] - allx
        r = np.linalg.norm(d, axis=1)
        near = (r > 0) & (r < 2 * h)
        grad = (_dwdr(r[near], h, 2) / r[near])[:, None] * d[near]
        force = -np.sum((vol * vol * 2 * p) * grad, axis=0)
        core = (np.arange(len(allx)) < len(xi)) & (r < r0)
        assert core.sum() == cored
        force += np.sum((k * (1 - r[core] / r0) ** 2 / r[core])[:, None] * d[core], axis=0)
        assert a[nb + i] == pytest.approx(force / m[nb + i], rel=1e-5, abs=1e-9), i
