r"""How a pair kernel visits a particle's neighbours: from the stored list, or from the cell table.

Every pair pass of a step (rates, dummy stresses, momentum, body forces) walks particle i's neighbours with
the same four device functions, so it does not know where they come from:

.. code-block:: python

    ci = nb_home(nbr, i)                  # i's cell at the last build
    xri = nb_ref(nbr, i)                  # i's position at the last build
    for g in range(nbr.groups):           # 1 (list) or the 9 / 27 cells around ci
        span = nb_span(nbr, i, ci, g)
        for k in range(span[0], span[1]):
            j = nb_pick(nbr, i, xri, ci, g, k)
            if j < 0:
                continue
            ...                           # the pair (i, j)

``search = "list"`` reads the table that :class:`~icesph.neighbors.NeighborList` filled at its last build
(``max_neighbors`` int32 per particle: 480 of the 782 bytes per particle of a 3D float32 run), one row per
particle in one flat array: the rows of the particles before the water (ice and bodies) ``width`` long, the
water's ``water_width`` long (:func:`neighbor_row`), since a water particle at twice the ice's spacing reaches
eight times the volume, and a table as wide as its rows for every particle is the largest array of a mixed run.
``search = "cells"`` keeps no table: each pass walks the cells of the last build again and takes a
candidate under exactly the tests the list's build applies (not i itself, closer than ``radius + skin`` at
the build's positions, binned in the visited cell, which tells apart two cells hashed to one slot). The two
visit the same neighbours in the same order, so a run gives the same figures bit for bit either way; the
cells trade memory for the candidate tests that every pass repeats (about seven candidates per neighbour
in 3D), which the list pays once per build.
"""

import functools

import warp as wp

from ..types import vec_type

__all__ = ["SEARCHES", "cell_funcs", "meets_solid_func", "neighbor_struct", "neighbor_access", "reach_func", "row_func"]

#: the ways a pair kernel can find its neighbours (``numerics.neighbor_search``)
SEARCHES = ("list", "cells")

EMPTY = -1

#: the multipliers of the cell hash (x, y, z), shared by the device and the host copy of the table's order
#: (:func:`icesph.neighbors.ordering.cell_slot_order`)
HASH_X, HASH_Y, HASH_Z = 73856093, 19349663, 83492791


@functools.cache
def cell_funcs(F):
    """``cell_of(x, inv_cell)`` (integer cell coordinates) and ``hash_cell(c, mask)`` (table slot): the one
    binning rule of the build and of the cell walk."""
    V = vec_type(F)

    @wp.func
    def cell_of(x: V, inv_cell: F) -> wp.vec3i:
        return wp.vec3i(
            int(wp.floor(x[0] * inv_cell)), int(wp.floor(x[1] * inv_cell)), int(wp.floor(x[2] * inv_cell))
        )

    @wp.func
    def hash_cell(c: wp.vec3i, mask: wp.uint32) -> int:
        hx = wp.uint32(c[0]) * wp.uint32(HASH_X)
        hy = wp.uint32(c[1]) * wp.uint32(HASH_Y)
        hz = wp.uint32(c[2]) * wp.uint32(HASH_Z)
        return int((hx ^ hy ^ hz) & mask)

    return cell_of, hash_cell


@functools.cache
def neighbor_struct(F):
    """The Warp struct a pair kernel receives: the list (``count``, ``index``) and the cell table of the
    last build (``sorted_index``, ``cell_start``, ``cell_end``, ``x_ref``) with its constants. The arrays a
    search does not read hold one element. ``reach_sq`` is (radius + skin)^2; with water particles at
    another spacing (``water_start``: the first water particle), a pair with a water particle in it reaches
    ``reach_water_sq`` instead (the water's larger support) and the cells have that side. ``index`` holds the
    rows of the list, ``width`` entries for a particle before ``water_start`` and ``water_width`` for a water
    particle (:func:`neighbor_row`). ``meets_solid`` holds, for each particle from ``solid_end`` (the first
    after the solid) to ``water_start``, whether the last build found a particle of the solid within its
    reach (:func:`meets_solid_func`); ``solid_end`` 0: no flags (one element)."""
    V = vec_type(F)

    @wp.struct
    class Neighbors:
        count: wp.array(dtype=wp.int32)
        index: wp.array(dtype=wp.int32)
        width: int
        water_width: int
        sorted_index: wp.array(dtype=wp.int32)
        cell_start: wp.array(dtype=wp.int32)
        cell_end: wp.array(dtype=wp.int32)
        x_ref: wp.array(dtype=V)
        inv_cell: F
        reach_sq: F
        reach_water_sq: F
        water_start: int
        mask: wp.uint32
        groups: int
        solid_end: int
        meets_solid: wp.array(dtype=wp.int32)

    return Neighbors


@functools.cache
def row_func(F):
    """``neighbor_row(nb, i)``: where particle i's row of the list starts in ``nb.index`` (int64: a table of a
    few million water particles holds more than 2^31 entries)."""
    NB = neighbor_struct(F)

    @wp.func
    def neighbor_row(nb: NB, i: int) -> wp.int64:
        if i < nb.water_start:
            return wp.int64(i) * wp.int64(nb.width)
        return wp.int64(nb.water_start) * wp.int64(nb.width) + wp.int64(i - nb.water_start) * wp.int64(nb.water_width)

    return neighbor_row


@functools.cache
def meets_solid_func(F):
    """``nb_meets_solid(nb, i)``, for a particle i from ``nb.solid_end`` to ``nb.water_start`` (a clamp or a
    body particle): whether the last build found a solid particle within its reach. Between two builds no
    particle comes within reach that was not listed at the build (the Verlet skin), so a pass that only takes
    i's solid neighbours (the dummies' stress, the ice's force on a body) can skip i's walk where this is
    False and get the same figures bit for bit: the walk would have found nothing. Without flags
    (``solid_end`` 0, or after a restore until the next build): True."""
    NB = neighbor_struct(F)

    @wp.func
    def nb_meets_solid(nb: NB, i: int) -> bool:
        if nb.solid_end == 0:
            return True
        return nb.meets_solid[i - nb.solid_end] != 0

    return nb_meets_solid


@functools.cache
def reach_func(F, multires: bool):
    """``pair_reach_sq(nb, i, j)``: the squared reach of the pair (i, j), by the pair of phases with
    ``multires`` (water at another spacing than the ice), else the one reach of every pair."""
    NB = neighbor_struct(F)

    @wp.func
    def pair_reach_sq(nb: NB, i: int, j: int) -> F:
        if wp.static(multires):
            if i >= nb.water_start or j >= nb.water_start:
                return nb.reach_water_sq
        return nb.reach_sq

    return pair_reach_sq


@functools.cache
def neighbor_access(dim: int, F, search: str, multires: bool = False):
    """``(nb_home, nb_ref, nb_span, nb_pick)`` for ``search`` in :data:`SEARCHES` (see the module text);
    ``multires``: pair reaches by the pair of phases (:func:`reach_func`)."""
    if search not in SEARCHES:
        raise ValueError(f"neighbour search must be one of {SEARCHES}, got {search!r}")
    V = vec_type(F)
    NB = neighbor_struct(F)
    cells = search == "cells"
    cell_of, hash_cell = cell_funcs(F)
    pair_reach_sq = reach_func(F, multires)
    neighbor_row = row_func(F)

    @wp.func
    def group_cell(ci: wp.vec3i, g: int) -> wp.vec3i:
        # the order of the build's loops: x fastest, then y, then z (2D: the z = 0 layer only)
        dz = int(0)
        if wp.static(dim == 3):
            dz = g / 9 - 1
        return wp.vec3i(ci[0] + g % 3 - 1, ci[1] + (g / 3) % 3 - 1, ci[2] + dz)

    @wp.func
    def nb_home(nb: NB, i: int) -> wp.vec3i:
        if wp.static(cells):
            return cell_of(nb.x_ref[i], nb.inv_cell)
        return wp.vec3i(0, 0, 0)

    @wp.func
    def nb_ref(nb: NB, i: int) -> V:
        if wp.static(cells):
            return nb.x_ref[i]
        return V()

    @wp.func
    def nb_span(nb: NB, i: int, ci: wp.vec3i, g: int) -> wp.vec2i:
        if wp.static(cells):
            slot = hash_cell(group_cell(ci, g), nb.mask)
            start = nb.cell_start[slot]
            if start == EMPTY:
                return wp.vec2i(0, 0)
            return wp.vec2i(start, nb.cell_end[slot])
        return wp.vec2i(0, nb.count[i])

    @wp.func
    def nb_pick(nb: NB, i: int, xri: V, ci: wp.vec3i, g: int, k: int) -> int:
        if wp.static(cells):
            j = nb.sorted_index[k]
            if j == i:
                return -1
            xj = nb.x_ref[j]
            d = xri - xj
            if not (wp.dot(d, d) < pair_reach_sq(nb, i, j)):
                return -1
            cj = cell_of(xj, nb.inv_cell)
            c = group_cell(ci, g)
            if cj[0] != c[0] or cj[1] != c[1] or cj[2] != c[2]:
                return -1
            return j
        return nb.index[neighbor_row(nb, i) + wp.int64(k)]

    return nb_home, nb_ref, nb_span, nb_pick
