r"""Hashed cell list and fixed-capacity neighbour lists, built on the device without host round trips.

Each particle is binned into a cubic cell of side :math:`2h` (the kernel support); the integer cell
coordinates are hashed into a power-of-two table, particles are sorted by hash with Warp's radix sort, and
the start/end of each occupied slot is recorded. A particle's neighbours are then collected from the 9
(2D) or 27 (3D) cells around it into a list of at most ``max_neighbors`` entries, which every pair kernel of
the step reads. Two cells that hash to the same slot are told apart by recomputing the candidate's cell
coordinates, so a collision costs time, never a duplicate neighbour.

The list holds every pair closer than ``radius + skin`` (a Verlet skin). It is rebuilt only when some
particle has moved more than ``skin / 2`` since the last build; the decision is taken on the device (a
flag that the build kernels read), so :meth:`NeighborList.build` is a fixed sequence of launches with no
host round trip, which can be replayed or recorded into a CUDA graph. Pair kernels skip listed pairs beyond
``radius``. All arrays are allocated once. If a particle has more neighbours than the capacity,
``overflow`` is set and the host reports it at the next check (the list is then incomplete, so the run
stops).

With ``search = "cells"`` the list is not collected: the build bins and sorts the particles and keeps
their positions (``x_ref``), and each pair kernel walks the cells itself with the same tests
(:mod:`icesph.neighbors.access`). That drops the table, the largest array of a run.

In 2D the positions are ``vec3`` with z = 0 and only the cells of the z = 0 layer are visited.
"""

import functools

import numpy as np
import warp as wp

from ..types import vec_type
from .access import EMPTY, SEARCHES, cell_funcs, neighbor_access, neighbor_struct, reach_func, row_func

__all__ = ["NeighborList", "neighbor_kernels"]

_EMPTY = EMPTY


@functools.cache
def _kernels(dim: int, F, multires: bool = False):
    V = vec_type(F)
    NB = neighbor_struct(F)
    cell_of, hash_cell = cell_funcs(F)
    pair_reach_sq = reach_func(F, multires)
    neighbor_row = row_func(F)

    @wp.kernel(module="unique", enable_backward=False)
    def reset_flag(
        # outputs
        rebuild: wp.array(dtype=wp.int32),
    ):
        rebuild[0] = 0

    @wp.kernel(module="unique", enable_backward=False)
    def check_moved(
        x: wp.array(dtype=V),
        x_ref: wp.array(dtype=V),
        half_skin_sq: F,
        # outputs
        rebuild: wp.array(dtype=wp.int32),
    ):
        i = wp.tid()
        d = x[i] - x_ref[i]
        if not (wp.dot(d, d) <= half_skin_sq):
            rebuild[0] = 1

    @wp.kernel(module="unique", enable_backward=False)
    def bin_particles(
        x: wp.array(dtype=V),
        inv_cell: F,
        mask: wp.uint32,
        rebuild: wp.array(dtype=wp.int32),
        # outputs
        keys: wp.array(dtype=wp.int32),
        values: wp.array(dtype=wp.int32),
    ):
        i = wp.tid()
        if rebuild[0] == 0:
            return
        keys[i] = hash_cell(cell_of(x[i], inv_cell), mask)
        values[i] = i

    @wp.kernel(module="unique", enable_backward=False)
    def clear_table(
        rebuild: wp.array(dtype=wp.int32),
        # outputs
        cell_start: wp.array(dtype=wp.int32),
        cell_end: wp.array(dtype=wp.int32),
    ):
        s = wp.tid()
        if rebuild[0] == 0:
            return
        cell_start[s] = _EMPTY
        cell_end[s] = _EMPTY

    @wp.kernel(module="unique", enable_backward=False)
    def find_cell_ranges(
        keys: wp.array(dtype=wp.int32),
        n: int,
        rebuild: wp.array(dtype=wp.int32),
        # outputs
        cell_start: wp.array(dtype=wp.int32),
        cell_end: wp.array(dtype=wp.int32),
    ):
        k = wp.tid()
        if rebuild[0] == 0:
            return
        key = keys[k]
        if k == 0:
            cell_start[key] = 0
        elif keys[k - 1] != key:
            cell_start[key] = k
            cell_end[keys[k - 1]] = k
        if k == n - 1:
            cell_end[key] = n

    @wp.kernel(module="unique", enable_backward=False)
    def collect_neighbors(
        tid_offset: int,
        x: wp.array(dtype=V),
        sorted_index: wp.array(dtype=wp.int32),
        cell_start: wp.array(dtype=wp.int32),
        cell_end: wp.array(dtype=wp.int32),
        inv_cell: F,
        nb: NB,
        mask: wp.uint32,
        rebuild: wp.array(dtype=wp.int32),
        # outputs
        nbr_count: wp.array(dtype=wp.int32),
        nbr_index: wp.array(dtype=wp.int32),
        overflow: wp.array(dtype=wp.int32),
        x_ref: wp.array(dtype=V),
        peak: wp.array(dtype=wp.int32),
        meets_solid: wp.array(dtype=wp.int32),
    ):
        i = wp.tid() + tid_offset
        if rebuild[0] == 0:
            return
        # this particle's row and its width: the water's rows are as wide as its reach needs
        row = neighbor_row(nb, i)
        max_neighbors = nb.width
        phase = int(0)
        if i >= nb.water_start:
            max_neighbors = nb.water_width
            phase = 1
        xi = x[i]
        x_ref[i] = xi
        ci = cell_of(xi, inv_cell)
        count = int(0)
        meets = int(0)  # a solid particle among the listed ones (nb.meets_solid)
        zlo = int(0)
        zhi = int(1)
        if wp.static(dim == 3):
            zlo = -1
            zhi = 2
        for dz in range(zlo, zhi):
            for dy in range(-1, 2):
                for dx in range(-1, 2):
                    c = wp.vec3i(ci[0] + dx, ci[1] + dy, ci[2] + dz)
                    slot = hash_cell(c, mask)
                    start = cell_start[slot]
                    if start != _EMPTY:
                        for k in range(start, cell_end[slot]):
                            j = sorted_index[k]
                            if j != i:
                                xj = x[j]
                                d = xi - xj
                                if wp.dot(d, d) < pair_reach_sq(nb, i, j):
                                    cj = cell_of(xj, inv_cell)
                                    if cj[0] == c[0] and cj[1] == c[1] and cj[2] == c[2]:
                                        if count < max_neighbors:
                                            nbr_index[row + wp.int64(count)] = j
                                            if j < nb.solid_end:
                                                meets = 1
                                        count += 1
        wp.atomic_max(peak, phase, count)
        if count > max_neighbors:
            overflow[0] = i + 1
            count = max_neighbors
        nbr_count[i] = count
        if i >= nb.solid_end and i < nb.water_start and nb.solid_end > 0:
            meets_solid[i - nb.solid_end] = meets

    @wp.kernel(module="unique", enable_backward=False)
    def store_ref(
        x: wp.array(dtype=V),
        rebuild: wp.array(dtype=wp.int32),
        # outputs
        x_ref: wp.array(dtype=V),
    ):
        # the cell walk (search "cells") bins at and tests against these positions, as collect_neighbors does
        i = wp.tid()
        if rebuild[0] == 0:
            return
        x_ref[i] = x[i]

    nb_home, nb_ref, nb_span, nb_pick = neighbor_access(dim, F, "cells", multires)

    @wp.kernel(module="unique", enable_backward=False)
    def mark_solid(
        tid_offset: int,
        nb: NB,
        rebuild: wp.array(dtype=wp.int32),
        # outputs
        meets_solid: wp.array(dtype=wp.int32),
    ):
        # the cell walk's nb.meets_solid (the list's build marks its rows as it collects them)
        i = wp.tid() + tid_offset
        if rebuild[0] == 0:
            return
        meets = int(0)
        ci = nb_home(nb, i)
        xri = nb_ref(nb, i)
        for g in range(nb.groups):
            span = nb_span(nb, i, ci, g)
            for k in range(span[0], span[1]):
                j = nb_pick(nb, i, xri, ci, g, k)
                if j >= 0 and j < nb.solid_end:
                    meets = 1
        meets_solid[i - nb.solid_end] = meets

    return (reset_flag, check_moved, bin_particles, clear_table, find_cell_ranges, collect_neighbors, store_ref,
            mark_solid)


class NeighborList:
    """Neighbours within ``radius`` (+ ``skin``) of each of ``n`` particles, rebuilt by :meth:`build`.

    ``search = "list"``: the pair kernels read ``count`` (n,) int32 and ``index``, the rows of the list end to
    end (int32): ``max_neighbors`` entries for each particle before ``water_start``, ``water_max_neighbors``
    (default the same) for each water particle (:func:`icesph.neighbors.access.row_func`; :meth:`rows` gives
    them as a table on the host). ``search = "cells"``: no table; they walk the cell table of the last build
    (:mod:`icesph.neighbors.access`), ``count`` and ``index`` hold one element and the widths are ignored.
    Either way they receive :attr:`access`. ``overflow`` holds 0, or 1 + the index of a particle whose list
    was cut short; ``peak`` the most neighbours of a particle before the water's and of a water particle.
    With ``solid_end`` (the solid's particle count), each build also marks which of the particles from
    ``solid_end`` to ``water_start`` (clamps and bodies) have a solid particle within reach
    (``meets_solid``), so that the passes that take only the solid's pairs skip the others' walks.
    """

    def __init__(self, n: int, dim: int, F, radius: float, max_neighbors: int, device, skin: float = 0.0,
                 search: str = "list", table_bits: int | None = None, water_start: int | None = None,
                 water_radius: float | None = None, water_max_neighbors: int | None = None, solid_end: int = 0):
        if search not in SEARCHES:
            raise ValueError(f"neighbour search must be one of {SEARCHES}, got {search!r}")
        self.n = n
        self.dim = dim
        self.radius = radius
        self.skin = skin
        self.search = search
        listed = search == "list"
        self.max_neighbors = max_neighbors if listed else 0
        self.water_max_neighbors = (max_neighbors if water_max_neighbors is None else water_max_neighbors) if listed else 0
        self.device = device
        self._F = F
        # slots: the power of two at or above n (``table_bits`` given: 2**table_bits, e.g. a small table that
        # forces hash collisions in a test). A cell of side 2h + skin holds about 20 particles of a 3D lattice,
        # so even a sparse run fills at most a tenth of the slots or so; two slots that share a cell only cost
        # the walk a few candidates, which it tells apart by their cell (same neighbours, same order)
        table_bits = table_bits or max(4, (n - 1).bit_length())
        self.table_size = 1 << table_bits
        self._table_bits = table_bits
        self._mask = wp.uint32(self.table_size - 1)
        reach = radius + skin
        # water particles at a larger spacing: their pairs reach further, and the cells are as large as that
        self.multires = water_radius is not None and water_radius > radius
        water_reach = (water_radius + skin) if self.multires else reach
        self._inv_cell = F(1.0 / max(reach, water_reach))
        self._reach_sq = F(reach * reach)
        self._reach_water_sq = F(water_reach * water_reach)
        self._water_start = n if water_start is None else int(water_start)
        self._half_skin_sq = F((0.5 * skin) ** 2)
        self.keys = wp.zeros(2 * n, dtype=wp.int32, device=device)
        self.sorted_index = wp.zeros(2 * n, dtype=wp.int32, device=device)
        self.cell_start = wp.zeros(self.table_size, dtype=wp.int32, device=device)
        self.cell_end = wp.zeros(self.table_size, dtype=wp.int32, device=device)
        self.count = wp.zeros(n if listed else 1, dtype=wp.int32, device=device)
        ws = min(self._water_start, n)
        self.entries = ws * self.max_neighbors + (n - ws) * self.water_max_neighbors if listed else 1
        self.index = wp.zeros(max(self.entries, 1), dtype=wp.int32, device=device)
        self.overflow = wp.zeros(1, dtype=wp.int32, device=device)
        #: the most neighbours a particle before the water's and a water particle had at a build, before the
        #: list was cut to the capacity
        self.peak = wp.zeros(2, dtype=wp.int32, device=device)
        self.rebuild = wp.zeros(1, dtype=wp.int32, device=device)
        #: the particles from ``solid_end`` to ``water_start`` (the clamps and the bodies) whose reach held a
        #: solid particle at the last build (:func:`icesph.neighbors.access.meets_solid_func`); all 1 until a
        #: build, so that a pass walks every row (0 of them without ``solid_end``)
        self.solid_end = int(solid_end) if 0 < solid_end < min(self._water_start, n) else 0
        self._flagged = min(self._water_start, n) - self.solid_end if self.solid_end else 0
        self.meets_solid = wp.ones(max(self._flagged, 1), dtype=wp.int32, device=device)
        V = vec_type(F)
        self.x_ref = wp.full(n, value=V(F(1.0e30), F(1.0e30), F(1.0e30)), dtype=V, device=device)
        self._k = _kernels(dim, F, self.multires)
        a = neighbor_struct(F)()
        a.count, a.index, a.x_ref = self.count, self.index, self.x_ref
        a.width, a.water_width = self.max_neighbors, self.water_max_neighbors
        a.sorted_index, a.cell_start, a.cell_end = self.sorted_index, self.cell_start, self.cell_end
        a.inv_cell, a.reach_sq, a.mask = self._inv_cell, self._reach_sq, self._mask
        a.reach_water_sq, a.water_start = self._reach_water_sq, self._water_start
        a.groups = 1 if listed else 3 ** dim
        a.solid_end, a.meets_solid = self.solid_end, self.meets_solid
        #: what the pair kernels receive (:func:`icesph.neighbors.access.neighbor_struct`)
        self.access = a

    def _add_binning(self, plan, x: wp.array) -> None:
        _, _, bin_particles, clear_table, find_cell_ranges = self._k[:5]
        n = self.n
        plan.add(bin_particles, n, [x, self._inv_cell, self._mask, self.rebuild], [self.keys, self.sorted_index])
        # outside the CPU graphs: Warp 1.20's CPU graph replay of a radix sort failed at random in a long test
        # session ("radix-sort pointer resolution failed"), after the step's first launches had run
        plan.add_call(lambda: wp.utils.radix_sort_pairs(self.keys, self.sorted_index, n, end_bit=self._table_bits),
                      cpu_graph=False)
        plan.add(clear_table, self.table_size, [self.rebuild], [self.cell_start, self.cell_end])
        plan.add(find_cell_ranges, n, [self.keys, n, self.rebuild], [self.cell_start, self.cell_end])

    def add_to_plan(self, plan, x: wp.array) -> None:
        """Append the launches of a rebuild from positions ``x`` to a :class:`LaunchPlan`."""
        reset, moved, _, _, _, collect, store_ref, mark_solid = self._k
        n = self.n
        plan.add(reset, 1, [], [self.rebuild])
        plan.add(moved, n, [x, self.x_ref, self._half_skin_sq], [self.rebuild])
        self._add_binning(plan, x)
        if self.search == "cells":
            plan.add(store_ref, n, [x, self.rebuild], [self.x_ref])
            if self.solid_end:
                plan.add(mark_solid, self._flagged, [self.access, self.rebuild], [self.meets_solid],
                         offset=self.solid_end)
            return
        plan.add(
            collect, n,
            [x, self.sorted_index, self.cell_start, self.cell_end, self._inv_cell, self.access, self._mask,
             self.rebuild],
            [self.count, self.index, self.overflow, self.x_ref, self.peak, self.meets_solid],
            offset=0,
        )

    def restored(self) -> None:
        """After the arrays of a build (``x_ref``, ``count``, ``index``) were restored from a checkpoint: the cell
        table again (:meth:`restore_cells`), and every row walked until the next build, since the solid flags
        are those of another build (a checkpoint does not carry them: walking a row they would skip gives the
        same figures)."""
        self.meets_solid.fill_(1)
        self.restore_cells()

    def restore_cells(self) -> None:
        """After ``x_ref`` (and, for the list, ``count`` and ``index``) were restored from a checkpoint: bin
        the particles at ``x_ref`` again, which gives the cell table of the build that wrote them (the sort
        is deterministic), so the cell walk resumes bit for bit. The list needs no table between builds."""
        if self.search != "cells":
            return
        from ..integration.launcher import LaunchPlan

        self.rebuild.fill_(1)
        plan = LaunchPlan(self.device)
        self._add_binning(plan, self.x_ref)
        plan.run()
        self.rebuild.zero_()

    def rows(self) -> np.ndarray:
        """The list as a host table (n, the wider of the two widths) int32, each row's entries past its count
        (and past its own width) -1."""
        n, ws = self.n, min(self._water_start, self.n)
        width = max(self.max_neighbors, self.water_max_neighbors)
        flat, count = self.index.numpy(), self.count.numpy()
        out = np.full((n, width), -1, dtype=np.int32)
        parts = ((0, ws, 0, self.max_neighbors), (ws, n, ws * self.max_neighbors, self.water_max_neighbors))
        for lo, hi, start, w in parts:
            if hi > lo and w:
                block = flat[start:start + (hi - lo) * w].reshape(hi - lo, w)
                keep = np.arange(w)[None, :] < count[lo:hi, None]
                out[lo:hi, :w] = np.where(keep, block, -1)
        return out

    @classmethod
    def peak_counts(cls, x: wp.array, dim: int, F, radius: float, skin: float = 0.0, water_start: int | None = None,
                    water_radius: float | None = None) -> tuple[int, int]:
        """The most neighbours within ``radius + skin`` (a pair with a water particle: ``water_radius + skin``)
        that a particle before ``water_start`` and a water particle at ``x`` have, found with a table of width
        one (4 bytes per particle) and one thread, so the counts are exact."""
        from ..integration.launcher import LaunchPlan

        probe = cls(len(x), dim, F, radius, 1, x.device, skin=skin, water_start=water_start, water_radius=water_radius)
        plan = LaunchPlan(x.device)
        plan._split = False
        probe.add_to_plan(plan, x)
        plan.run()
        peak = probe.peak.numpy()
        return int(peak[0]), int(peak[1])

    @classmethod
    def peak_count(cls, x: wp.array, dim: int, F, radius: float, skin: float = 0.0, water_start: int | None = None,
                   water_radius: float | None = None) -> int:
        """The most neighbours any particle at ``x`` has (:meth:`peak_counts`, the larger of the two)."""
        return max(cls.peak_counts(x, dim, F, radius, skin, water_start, water_radius))

    def build(self, x: wp.array) -> None:
        """Rebuild (if needed) from positions ``x`` (n,) vec3, outside any plan."""
        from ..integration.launcher import LaunchPlan

        plan = LaunchPlan(self.device)
        self.add_to_plan(plan, x)
        plan.run()


def neighbor_kernels(dim: int, F, multires: bool = False) -> dict:
    """The kernels of a neighbour-list rebuild, by name (for the ahead-of-time CUDA build)."""
    names = ("reset_flag", "check_moved", "bin_particles", "clear_table", "find_cell_ranges", "collect_neighbors",
             "store_ref", "mark_solid")
    return dict(zip(names, _kernels(dim, F, multires)))
