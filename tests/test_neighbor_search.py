"""The cell walk (``numerics.neighbor_search = "cells"``: no neighbour table) against the stored list.

Reference: the list itself, which tests/test_neighbors.py checks against an O(N^2) brute force. The walk
must visit the same neighbours in the same order, so that a run gives the same figures bit for bit, and a
resumed run continues bit for bit: any difference in a summation order would show in the last bits.
"""

import functools

import numpy as np
import pytest
import warp as wp

from icesph.cases.registry import case_module
from icesph.config import load_case
from icesph.neighbors import NeighborList
from icesph.neighbors.access import neighbor_access, neighbor_struct
from icesph.run import Simulation
from icesph.types import vec_type

F = wp.float64
WIDTH = 256


@functools.cache
def _visit_kernel(dim: int, search: str):
    NB = neighbor_struct(F)
    nb_home, nb_ref, nb_span, nb_pick = neighbor_access(dim, F, search)

    @wp.kernel(module="unique", enable_backward=False)
    def visit(nbr: NB, count: wp.array(dtype=wp.int32), seen: wp.array2d(dtype=wp.int32)):
        i = wp.tid()
        c = int(0)
        nb_ci = nb_home(nbr, i)
        nb_xri = nb_ref(nbr, i)
        for nb_g in range(nbr.groups):
            nb_span_g = nb_span(nbr, i, nb_ci, nb_g)
            for k in range(nb_span_g[0], nb_span_g[1]):
                j = nb_pick(nbr, i, nb_xri, nb_ci, nb_g, k)
                if j < 0:
                    continue
                if c < WIDTH:
                    seen[i, c] = j
                c += 1
        count[i] = c

    return visit


def _visited(nl: NeighborList):
    count = wp.zeros(nl.n, dtype=wp.int32, device=nl.device)
    seen = wp.full((nl.n, WIDTH), value=-1, dtype=wp.int32, device=nl.device)
    wp.launch(_visit_kernel(nl.dim, nl.search), dim=nl.n, inputs=[nl.access, count, seen], device=nl.device)
    return count.numpy(), seen.numpy()


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("table_bits", [None, 3])  # 3: eight slots, so that neighbouring cells share slots
def test_the_cell_walk_visits_the_lists_neighbours_in_its_order(dim, table_bits, device):
    rng = np.random.default_rng(3 + dim)
    n = 1200 if dim == 2 else 2000
    x = np.zeros((n, 3))
    x[:, :dim] = rng.uniform(-0.6, 0.6, size=(n, dim))
    x[: n // 10, :dim] = rng.normal(-0.1, 0.02, size=(n // 10, dim))  # a clump: many per cell
    xw = wp.array(x, dtype=vec_type(F), device=device)
    radius, skin = 0.1, 0.02
    lists = NeighborList(n, dim, F, radius, WIDTH, device, skin=skin, table_bits=table_bits)
    cells = NeighborList(n, dim, F, radius, WIDTH, device, skin=skin, search="cells", table_bits=table_bits)
    lists.build(xw)
    cells.build(xw)
    assert lists.overflow.numpy()[0] == 0
    count, index = lists.count.numpy(), lists.rows()
    assert count.mean() > (10 if dim == 2 else 25)  # a test with neighbours to find
    got_count, got = _visited(cells)
    assert np.array_equal(got_count, count)
    for i in range(n):
        assert np.array_equal(got[i, : count[i]], index[i, : count[i]]), f"particle {i}"
    # the list read through the same functions is the list
    list_count, list_seen = _visited(lists)
    assert np.array_equal(list_count, count)
    assert all(np.array_equal(list_seen[i, : count[i]], index[i, : count[i]]) for i in range(n))


def _run(name: str, search: str, steps: int, extra=()):
    cfg = load_case(name, list(case_module(name).QUICK) + [f"numerics.neighbor_search={search}", *extra])
    sim = Simulation(cfg)
    x0 = sim.state.particle_x.numpy().copy()
    sim.advance(steps)
    return sim, x0


@pytest.mark.parametrize("name,steps,extra", [
    ("icebreaker", 150, ()),  # 3D: hull with Coulomb friction, water, clamps
    # 2D; a thin skin, so that the lists are rebuilt within the few steps
    ("sloping-structure", 600, ("setup.friction_coefficient=0.2", "numerics.neighbor_skin=0.01")),
])
def test_a_run_that_walks_the_cells_is_the_list_run_bit_for_bit(name, steps, extra):
    a, x0 = _run(name, "list", steps, extra)
    b, _ = _run(name, "cells", steps, extra)
    ref = b.solver.neighbors.x_ref.numpy()
    assert not np.array_equal(ref, x0), "no rebuild in the run: the walk's own rebinning went untested"
    assert b.solver.neighbors.index.shape == (1,) and a.solver.neighbors.max_neighbors >= 8
    sa, sb = a.state.to_numpy(), b.state.to_numpy()
    moved = np.abs(sa["particle_x"] - x0).max()
    assert moved > 0.0
    for key in sa:
        assert np.array_equal(sa[key], sb[key]), key
    assert np.array_equal(a.solver.body_impulse.numpy(), b.solver.body_impulse.numpy())


def test_restored_positions_give_the_cell_table_of_their_build(device):
    # a checkpoint carries x_ref only; the table is binned again from it (NeighborList.restore_cells)
    rng = np.random.default_rng(5)
    n = 800
    x0 = rng.uniform(-0.5, 0.5, size=(n, 3))
    x1 = x0 + rng.normal(0.0, 0.05, size=(n, 3))  # most particles in other cells
    built = NeighborList(n, 3, F, 0.1, WIDTH, device, skin=0.02, search="cells")
    built.build(wp.array(x1, dtype=vec_type(F), device=device))
    fresh = NeighborList(n, 3, F, 0.1, WIDTH, device, skin=0.02, search="cells")
    fresh.build(wp.array(x0, dtype=vec_type(F), device=device))
    fresh.x_ref.assign(built.x_ref.numpy())
    fresh.restore_cells()
    for name in ("sorted_index", "cell_start", "cell_end"):
        a, b = getattr(built, name).numpy(), getattr(fresh, name).numpy()
        if name == "sorted_index":
            a, b = a[:n], b[:n]
        assert np.array_equal(a, b), name
    assert fresh.rebuild.numpy()[0] == 0


@pytest.mark.slow
def test_a_resumed_run_that_walks_the_cells_continues_bit_for_bit():
    # 3D: by the checkpoint the hull has moved its particles into other cells, so a resumed run that kept
    # the table binned at the start would walk the wrong cells
    straight, x0 = _run("icebreaker", "cells", 240)
    first, _ = _run("icebreaker", "cells", 120)
    arrays = first.checkpoint_arrays()
    meta = first.checkpoint_meta()
    resumed, _ = _run("icebreaker", "cells", 0)
    table = ("sorted_index", "cell_start", "cell_end")
    nf, nr = first.solver.neighbors, resumed.solver.neighbors
    assert not all(np.array_equal(getattr(nf, k).numpy(), getattr(nr, k).numpy()) for k in table)
    resumed.restore(arrays, meta)
    for k in table:
        assert np.array_equal(getattr(nf, k).numpy(), getattr(nr, k).numpy()), k
    resumed.advance(120)
    a, b = straight.state.to_numpy(), resumed.state.to_numpy()
    for key in a:
        assert np.array_equal(a[key], b[key]), key


def test_a_neighbour_table_too_large_for_the_free_memory_stops_with_one_line(monkeypatch):
    # the table of the quick icebreaker is a few MB: with 1 MB "free" the run stops before allocating it,
    # naming the key and the way out; the cell walk needs no table, so it starts
    import icesph.integration.solver as solver_module
    from icesph.errors import CaseError

    monkeypatch.setattr(solver_module, "free_bytes", lambda device: 1_000_000)
    cfg = load_case("icebreaker", list(case_module("icebreaker").QUICK))
    with pytest.raises(CaseError) as e:
        Simulation(cfg)
    msg = str(e.value)
    assert msg.startswith("numerics.neighbor_search = 'list': the neighbour table of 7944 particles")
    assert "0.001 GB free" in msg and "numerics.neighbor_search = 'cells'" in msg
    cells = load_case("icebreaker", list(case_module("icebreaker").QUICK) + ["numerics.neighbor_search=cells"])
    assert Simulation(cells).solver.neighbors.index.shape == (1,)


@pytest.mark.parametrize("search", ["list", "cells"])
def test_the_build_marks_the_rows_that_meet_the_solid(search, device):
    # reference: the rows themselves (the list's, which test_neighbors.py checks by brute force): a particle
    # between the solid and the water is marked where its row holds a solid particle, after each build
    rng = np.random.default_rng(11)
    n, solid_end, water_start = 1500, 400, 1100
    x = np.zeros((n, 3))
    x[:, :2] = rng.uniform(-0.6, 0.6, size=(n, 2))
    x[:solid_end, 0] = rng.uniform(-0.6, -0.2, size=solid_end)  # the solid on one side: many rows without it
    radius, skin = 0.1, 0.02
    lists = NeighborList(n, 2, F, radius, WIDTH, device, skin=skin, water_start=water_start)
    marked = NeighborList(n, 2, F, radius, WIDTH, device, skin=skin, search=search, water_start=water_start,
                          solid_end=solid_end)
    assert marked.meets_solid.numpy().tolist() == [1] * (water_start - solid_end)  # before a build: walk all
    for shift in (0.0, 0.15):  # a second build after the solid moved into other rows
        x[:solid_end, 0] += shift
        xw = wp.array(x, dtype=vec_type(F), device=device)
        lists.build(xw)
        marked.build(xw)
        rows = lists.rows()[solid_end:water_start]
        want = ((rows >= 0) & (rows < solid_end)).any(axis=1)
        got = marked.meets_solid.numpy().astype(bool)
        assert 50 < want.sum() < len(want) - 50, "a test with rows of both kinds"
        assert np.array_equal(got, want)
    marked.restored()  # the flags of another build are forgotten
    assert marked.meets_solid.numpy().all()


@pytest.mark.parametrize("name,steps,extra", [
    # 3D: hull with Coulomb friction, clamps, most of the hull away from the ice (the cell walk's marks: the
    # test above, and the cell walk's run against the list's)
    ("icebreaker", 150, ()),
    ("sloping-structure", 600, ("numerics.neighbor_skin=0.01",)),  # 2D, rebuilt within the run
    ("flexural-wave", 60, ("water.ice_substeps=3",)),  # water as particles, the ice's steps between the water's
])
def test_skipping_the_rows_that_meet_no_solid_changes_no_figure(name, steps, extra, monkeypatch):
    from icesph.integration import solver

    def run(mark):
        monkeypatch.setattr(solver, "MARK_SOLID_ROWS", mark)
        cfg = load_case(name, list(case_module(name).QUICK) + list(extra))
        sim = Simulation(cfg)
        sim.advance(steps)
        return sim

    a, b = run(True), run(False)
    flags = a.solver.neighbors.meets_solid.numpy()
    assert a.solver.neighbors.solid_end > 0 and b.solver.neighbors.solid_end == 0
    assert 0 < flags.sum() < len(flags), "a run with rows of both kinds"
    sa, sb = a.state.to_numpy(), b.state.to_numpy()
    for key in sa:
        assert np.array_equal(sa[key], sb[key]), key
    assert np.array_equal(a.solver.body_impulse.numpy(), b.solver.body_impulse.numpy())
    if a.solver.water_impulse is not None:
        assert np.array_equal(a.solver.water_impulse.numpy(), b.solver.water_impulse.numpy())
