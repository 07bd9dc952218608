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
    index = nl.index.numpy()
    assert nl.overflow.numpy()[0] == 0
    d2 = np.sum((x[:, None, :] - x[None, :, :]) ** 2, axis=-1)
    for i in range(n):
        expected = set(np.nonzero((d2[i] < radius * radius) & (np.arange(n) != i))[0].tolist())
        got = index[i, : count[i]].tolist()
        assert len(got) == len(set(got)), f"duplicate neighbour for particle {i}"
        assert set(got) == expected, f"particle {i}"


def test_overflow_is_reported(device):
    n = 50
    x = np.zeros((n, 3))
    x[:, 0] = np.linspace(0, 1e-3, n)
    nl = NeighborList(n, 2, wp.float64, 0.1, 8, device)
    nl.build(wp.array(x, dtype=vec_type(wp.float64), device=device))
    assert nl.overflow.numpy()[0] > 0


@pytest.mark.parametrize("dim", [2, 3])
def test_peak_count_is_the_brute_force_maximum(dim, device):
    # the neighbour table's width comes from this count (icesph.integration.solver.neighbor_capacity)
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
    # (118 under the H/8 sheet against the 96 the table had; about 800 under the 3D floe): the table holds
    # the start's peak with the margin a run needs, and never less than the peak itself
    from icesph.config import load_case
    from icesph.integration.solver import NEIGHBOR_MARGIN, _water_radius
    from icesph.run import Simulation

    sim = Simulation(load_case(case, override))
    m, nb = sim.model, sim.solver.neighbors
    peak = NeighborList.peak_count(m.particle_x0, m.dim, m.scalar, 2.0 * m.smoothing_length, nb.skin,
                                   water_start=m.body_end, water_radius=_water_radius(m))
    assert nb.max_neighbors >= NEIGHBOR_MARGIN * peak, (nb.max_neighbors, peak)
