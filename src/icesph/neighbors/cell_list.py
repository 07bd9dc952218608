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

In 2D the positions are ``vec3`` with z = 0 and only the cells of the z = 0 layer are visited.
"""

import functools

import warp as wp

from ..types import vec_type

__all__ = ["NeighborList", "neighbor_kernels"]

_EMPTY = -1


@functools.cache
def _kernels(dim: int, F):
    V = vec_type(F)

    @wp.func
    def cell_of(x: V, inv_cell: F) -> wp.vec3i:
        return wp.vec3i(
            int(wp.floor(x[0] * inv_cell)), int(wp.floor(x[1] * inv_cell)), int(wp.floor(x[2] * inv_cell))
        )

    @wp.func
    def hash_cell(c: wp.vec3i, mask: wp.uint32) -> int:
        hx = wp.uint32(c[0]) * wp.uint32(73856093)
        hy = wp.uint32(c[1]) * wp.uint32(19349663)
        hz = wp.uint32(c[2]) * wp.uint32(83492791)
        return int((hx ^ hy ^ hz) & mask)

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
        radius_sq: F,
        mask: wp.uint32,
        max_neighbors: int,
        rebuild: wp.array(dtype=wp.int32),
        # outputs
        nbr_count: wp.array(dtype=wp.int32),
        nbr_index: wp.array2d(dtype=wp.int32),
        overflow: wp.array(dtype=wp.int32),
        x_ref: wp.array(dtype=V),
        peak: wp.array(dtype=wp.int32),
    ):
        i = wp.tid() + tid_offset
        if rebuild[0] == 0:
            return
        xi = x[i]
        x_ref[i] = xi
        ci = cell_of(xi, inv_cell)
        count = int(0)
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
                                if wp.dot(d, d) < radius_sq:
                                    cj = cell_of(xj, inv_cell)
                                    if cj[0] == c[0] and cj[1] == c[1] and cj[2] == c[2]:
                                        if count < max_neighbors:
                                            nbr_index[i, count] = j
                                        count += 1
        wp.atomic_max(peak, 0, count)
        if count > max_neighbors:
            overflow[0] = i + 1
            count = max_neighbors
        nbr_count[i] = count

    return reset_flag, check_moved, bin_particles, clear_table, find_cell_ranges, collect_neighbors


class NeighborList:
    """Neighbours within ``radius`` (+ ``skin``) of each of ``n`` particles, rebuilt by :meth:`build`.

    Attributes read by the pair kernels: ``count`` (n,) int32 and ``index`` (n, max_neighbors) int32.
    ``overflow`` holds 0, or 1 + the index of a particle whose list was cut short.
    """

    def __init__(self, n: int, dim: int, F, radius: float, max_neighbors: int, device, skin: float = 0.0):
        self.n = n
        self.dim = dim
        self.radius = radius
        self.skin = skin
        self.max_neighbors = max_neighbors
        self.device = device
        self._F = F
        table_bits = max(4, (2 * n - 1).bit_length())
        self.table_size = 1 << table_bits
        self._table_bits = table_bits
        self._mask = wp.uint32(self.table_size - 1)
        reach = radius + skin
        self._inv_cell = F(1.0 / reach)
        self._reach_sq = F(reach * reach)
        self._half_skin_sq = F((0.5 * skin) ** 2)
        self.keys = wp.zeros(2 * n, dtype=wp.int32, device=device)
        self.sorted_index = wp.zeros(2 * n, dtype=wp.int32, device=device)
        self.cell_start = wp.zeros(self.table_size, dtype=wp.int32, device=device)
        self.cell_end = wp.zeros(self.table_size, dtype=wp.int32, device=device)
        self.count = wp.zeros(n, dtype=wp.int32, device=device)
        self.index = wp.zeros((n, max_neighbors), dtype=wp.int32, device=device)
        self.overflow = wp.zeros(1, dtype=wp.int32, device=device)
        #: the most neighbours any particle had at a build, before the list was cut to the capacity (on the
        #: CPU, where a build runs on two threads, a diagnostic only: the two halves race on it)
        self.peak = wp.zeros(1, dtype=wp.int32, device=device)
        self.rebuild = wp.zeros(1, dtype=wp.int32, device=device)
        V = vec_type(F)
        self.x_ref = wp.full(n, value=V(F(1.0e30), F(1.0e30), F(1.0e30)), dtype=V, device=device)
        self._k = _kernels(dim, F)

    def add_to_plan(self, plan, x: wp.array) -> None:
        """Append the launches of a rebuild from positions ``x`` to a :class:`LaunchPlan`."""
        reset, moved, bin_particles, clear_table, find_cell_ranges, collect = self._k
        n = self.n
        plan.add(reset, 1, [], [self.rebuild])
        plan.add(moved, n, [x, self.x_ref, self._half_skin_sq], [self.rebuild])
        plan.add(bin_particles, n, [x, self._inv_cell, self._mask, self.rebuild], [self.keys, self.sorted_index])
        plan.add_call(lambda: wp.utils.radix_sort_pairs(self.keys, self.sorted_index, n, end_bit=self._table_bits))
        plan.add(clear_table, self.table_size, [self.rebuild], [self.cell_start, self.cell_end])
        plan.add(find_cell_ranges, n, [self.keys, n, self.rebuild], [self.cell_start, self.cell_end])
        plan.add(
            collect, n,
            [x, self.sorted_index, self.cell_start, self.cell_end, self._inv_cell, self._reach_sq, self._mask,
             self.max_neighbors, self.rebuild],
            [self.count, self.index, self.overflow, self.x_ref, self.peak],
            offset=0,
        )

    @classmethod
    def peak_count(cls, x: wp.array, dim: int, F, radius: float, skin: float = 0.0) -> int:
        """The most neighbours within ``radius + skin`` that any of the particles at ``x`` has, found with a
        table of width one (4 bytes per particle) and one thread, so the count is exact."""
        from ..integration.launcher import LaunchPlan

        probe = cls(len(x), dim, F, radius, 1, x.device, skin=skin)
        plan = LaunchPlan(x.device)
        plan._split = False
        probe.add_to_plan(plan, x)
        plan.run()
        return int(probe.peak.numpy()[0])

    def build(self, x: wp.array) -> None:
        """Rebuild (if needed) from positions ``x`` (n,) vec3, outside any plan."""
        from ..integration.launcher import LaunchPlan

        plan = LaunchPlan(self.device)
        self.add_to_plan(plan, x)
        plan.run()


def neighbor_kernels(dim: int, F) -> dict:
    """The kernels of a neighbour-list rebuild, by name (for the ahead-of-time CUDA build)."""
    names = ("reset_flag", "check_moved", "bin_particles", "clear_table", "find_cell_ranges", "collect_neighbors")
    return dict(zip(names, _kernels(dim, F)))
