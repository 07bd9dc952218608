"""Hashed cell list against an O(N^2) brute force, in 2D and 3D, with negative coordinates and clumps."""

import numpy as np
import pytest
import warp as wp

from icesph.neighbors import NeighborList
from icesph.types import vec_type


@pytest.mark.parametrize("dim", [2, 3])
def test_matches_brute_force(dim, device):
    rng = np.random.default_rng(7 + dim)
    n = 1500 if dim == 2 else 2500
    x = np.zeros((n, 3))
    x[:, :dim] = rng.uniform(-1.0, 1.0, size=(n, dim))
    x[: n // 10, :dim] = rng.normal(0.3, 0.02, size=(n // 10, dim))  # a clump: many per cell
    radius = 0.11
    F = wp.float64
    nl = NeighborList(n, dim, F, radius, 256, device)
    nl.build(wp.array(x, dtype=vec_type(F), device=device))
    count = nl.count.numpy()
    index = nl.rows()
    assert nl.overflow.numpy()[0] == 0
    d2 = np.sum((x[:, None, :] - x[None, :, :]) ** 2, axis=-1)
    for i in range(n):
        expected = set(np.nonzero((d2[i] < radius * radius) & (np.arange(n) != i))[0].tolist())
        got = index[i, : count[i]].tolist()
        assert len(got) == len(set(got)), f"duplicate neighbour for particle {i}"
        assert set(got) == expected, f"particle {i}"


@pytest.mark.parametrize("dim", [2, 3])
def test_rows_of_two_widths_match_brute_force(dim, device):
    # the first half of the particles (ice and bodies) in rows of one width, the rest (water, reaching
    # further) in wider rows of one flat table: each row holds exactly the pairs closer than the pair's reach,
    # and a water row cut at the ice's width, or read at the ice's offsets, would not
    rng = np.random.default_rng(11 + dim)
    n = 1200 if dim == 2 else 2000
    x = np.zeros((n, 3))
    x[:, :dim] = rng.uniform(-0.5, 0.5, size=(n, dim)) * (1.0 if dim == 2 else 0.6)
    ws, radius, water_radius = n // 2, 0.1, 0.2
    width, water_width = (160, 320) if dim == 2 else (256, 512)
    F = wp.float64
    nl = NeighborList(n, dim, F, radius, width, device, water_start=ws, water_radius=water_radius,
                      water_max_neighbors=water_width)
    nl.build(wp.array(x, dtype=vec_type(F), device=device))
    assert nl.overflow.numpy()[0] == 0 and nl.entries == ws * width + (n - ws) * water_width
    count, rows = nl.count.numpy(), nl.rows()
    assert count[ws:].max() > width  # the water's rows need more than the ice's width
    d2 = np.sum((x[:, None, :] - x[None, :, :]) ** 2, axis=-1)
    water = np.arange(n) >= ws
    reach = np.where(water[:, None] | water[None, :], water_radius, radius)
    for i in range(n):
        expected = set(np.nonzero((d2[i] < reach[i] ** 2) & (np.arange(n) != i))[0].tolist())
        got = rows[i, : count[i]].tolist()
        assert len(got) == len(set(got)) and set(got) == expected, f"particle {i}"
    peaks = NeighborList.peak_counts(wp.array(x, dtype=vec_type(F), device=device), dim, F, radius,
                                     water_start=ws, water_radius=water_radius)
    assert peaks == (int(count[:ws].max()), int(count[ws:].max()))


def test_overflow_is_reported(device):
    n = 50
    x = np.zeros((n, 3))
    x[:, 0] = np.linspace(0, 1e-3, n)
    nl = NeighborList(n, 2, wp.float64, 0.1, 8, device)
    nl.build(wp.array(x, dtype=vec_type(wp.float64), device=device))
    assert nl.overflow.numpy()[0] > 0


@pytest.mark.parametrize("dim", [2, 3])
def test_peak_count_is_the_brute_force_maximum(dim, device):
    # the neighbour table's width comes from this count (icesph.integration.solver.neighbor_capacities)
    rng = np.random.default_rng(11 + dim)
    n = 1200
    x = np.zeros((n, 3))
    x[:, :dim] = rng.uniform(-1.0, 1.0, size=(n, dim))
    x[: n // 8, :dim] = rng.normal(-0.2, 0.03, size=(n // 8, dim))
    radius, skin = 0.1, 0.02
    d2 = np.sum((x[:, None, :] - x[None, :, :]) ** 2, axis=-1)
    expected = int(np.max(np.sum(d2 < (radius + skin) ** 2, axis=1) - 1))
    got = NeighborList.peak_count(wp.array(x, dtype=vec_type(wp.float64), device=device), dim, wp.float64, radius, skin)
    assert got == expected


def test_morton_order_interleaves_the_cell_bits():
    from icesph.neighbors.ordering import morton_codes, morton_order

    # the cells of a 2x2x2 block: code = x + 2y + 4z; one level up, each 2x2x2 block of blocks the same
    c = np.array([[x, y, z] for z in range(4) for y in range(4) for x in range(4)], dtype=float)
    codes = morton_codes(c + 0.5, 1.0)
    low = (c % 2) @ np.array([1, 2, 4])
    high = (c // 2) @ np.array([1, 2, 4])
    assert np.array_equal(codes, low + 8 * high)
    order = morton_order(c[::-1] + 0.5, 1.0)
    assert np.array_equal(np.sort(codes)[: 8], morton_codes(c[::-1][order[:8]] + 0.5, 1.0))
    with pytest.raises(ValueError, match="cells"):
        morton_codes(np.array([[0.0, 0, 0], [3.0e6, 0, 0]]), 1.0)


def test_cell_slot_order_is_the_order_of_the_search_table(device):
    # benchmarks/ordering.py times a reorder by the cell table with this host copy of the table's order; it
    # must be the device's: the radix sort of the hashed cells (negative coordinates included), by index in a slot
    from icesph.neighbors.ordering import cell_slot_order

    rng = np.random.default_rng(5)
    n = 3000
    x = rng.uniform(-1.0, 1.0, size=(n, 3))
    radius, skin = 0.1, 0.02
    nl = NeighborList(n, 3, wp.float64, radius, 1, device, skin=skin, search="cells")
    nl.build(wp.array(x, dtype=vec_type(wp.float64), device=device))
    got = cell_slot_order(x, radius + skin, nl._table_bits)
    assert np.array_equal(got, nl.sorted_index.numpy()[:n])


@pytest.mark.parametrize("case,override", [
    ("flexural-wave", ["numerics.spacing=0.005", "water.spacing_ratio=2"]),
    ("hydrostatic-tank-3d", ["setup.floe_thickness=0.04", "setup.floe_width=0.12",
                             'material={model = "elastic", density = 900.0, youngs_modulus = 1.0e6, poisson_ratio = 0.3}']),
])
def test_the_neighbour_table_holds_the_start_of_water_coarser_than_the_ice(case, override):
    # a water particle under fine ice reaches many more ice particles than the ice's lattice estimate counts
    # (118 under the H/8 sheet against the 96 the table had; about 800 under the 3D floe): each phase's rows
    # hold their own start's peak (counted here by brute force: a pair with a water particle in it reaches
    # 2 h_w + skin, any other 2 h + skin) with the margin a run needs; the ice's and the bodies' rows, which
    # reach 2 h among their own, are narrower than the water's
    from scipy.spatial import cKDTree

    from icesph.config import load_case
    from icesph.integration.solver import NEIGHBOR_MARGIN
    from icesph.run import Simulation

    sim = Simulation(load_case(case, override))
    m, nb = sim.model, sim.solver.neighbors
    x = m.particle_x0.numpy().astype(float)
    ws = m.body_end
    reach, reach_w = 2.0 * m.smoothing_length + nb.skin, 2.0 * m.water.smoothing_length + nb.skin
    solid, water = cKDTree(x[:ws]), cKDTree(x[ws:])
    peak_s = int(np.max(solid.query_ball_point(x[:ws], np.nextafter(reach, 0), return_length=True) - 1
                        + water.query_ball_point(x[:ws], np.nextafter(reach_w, 0), return_length=True)))
    peak_w = int(np.max(cKDTree(x).query_ball_point(x[ws:], np.nextafter(reach_w, 0), return_length=True) - 1))
    assert nb.max_neighbors >= NEIGHBOR_MARGIN * peak_s, (nb.max_neighbors, peak_s)
    assert nb.water_max_neighbors >= NEIGHBOR_MARGIN * peak_w, (nb.water_max_neighbors, peak_w)
    assert nb.max_neighbors < nb.water_max_neighbors
    assert nb.entries == ws * nb.max_neighbors + (len(x) - ws) * nb.water_max_neighbors
