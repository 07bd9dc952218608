r"""Hashed cell list and fixed-capacity neighbour lists, built on the device without host round trips.

Each particle is binned into a cubic cell of side :math:`2h` (the kernel support); the integer cell
coordinates are hashed into a power-of-two table, particles are sorted by hash with Warp's radix sort, and
the start/end of each occupied slot is recorded. A particle's neighbours are then collected from the 9
(2D) or 27 (3D) cells around it into a list of at most ``max_neighbors`` entries, which every pair kernel of
the step reads. Two cells that hash to the same slot are told apart by recomputing the candidate's cell
coordinates, so a collision costs time, never a duplicate neighbour.

All arrays are allocated once; :meth:`NeighborList.build` only launches kernels, so it can be recorded into
a CUDA graph. If a particle has more neighbours than the capacity, ``overflow`` is set and the host reports
it at the next check (the list is then incomplete, so the run stops).

In 2D the positions are ``vec3`` with z = 0 and only the cells of the z = 0 layer are visited.
"""

import functools

import warp as wp

from ..types import vec_type

__all__ = ["NeighborList"]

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

    @wp.kernel(module="unique")
    def bin_particles(
        x: wp.array(dtype=V),
        inv_cell: F,
        mask: wp.uint32,
        # outputs
        keys: wp.array(dtype=wp.int32),
        values: wp.array(dtype=wp.int32),
    ):
        i = wp.tid()
        keys[i] = hash_cell(cell_of(x[i], inv_cell), mask)
        values[i] = i

    @wp.kernel(module="unique")
    def clear_table(
        # outputs
        cell_start: wp.array(dtype=wp.int32),
        cell_end: wp.array(dtype=wp.int32),
    ):
        s = wp.tid()
        cell_start[s] = _EMPTY
        cell_end[s] = _EMPTY

    @wp.kernel(module="unique")
    def find_cell_ranges(
        keys: wp.array(dtype=wp.int32),
        n: int,
        # outputs
        cell_start: wp.array(dtype=wp.int32),
        cell_end: wp.array(dtype=wp.int32),
    ):
        k = wp.tid()
        key = keys[k]
        if k == 0:
            cell_start[key] = 0
        elif keys[k - 1] != key:
            cell_start[key] = k
            cell_end[keys[k - 1]] = k
        if k == n - 1:
            cell_end[key] = n

    @wp.kernel(module="unique")
    def collect_neighbors(
        x: wp.array(dtype=V),
        sorted_index: wp.array(dtype=wp.int32),
        cell_start: wp.array(dtype=wp.int32),
        cell_end: wp.array(dtype=wp.int32),
        inv_cell: F,
        radius_sq: F,
        mask: wp.uint32,
        max_neighbors: int,
        # outputs
        nbr_count: wp.array(dtype=wp.int32),
        nbr_index: wp.array2d(dtype=wp.int32),
        overflow: wp.array(dtype=wp.int32),
    ):
        i = wp.tid()
        xi = x[i]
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
        if count > max_neighbors:
            overflow[0] = i + 1
            count = max_neighbors
        nbr_count[i] = count

    return bin_particles, clear_table, find_cell_ranges, collect_neighbors


class NeighborList:
    """Neighbours within ``radius`` of each of ``n`` particles, rebuilt by :meth:`build`.

    Attributes read by the pair kernels: ``count`` (n,) int32 and ``index`` (n, max_neighbors) int32.
    ``overflow`` holds 0, or 1 + the index of a particle whose list was cut short.
    """

    def __init__(self, n: int, dim: int, F, radius: float, max_neighbors: int, device):
        self.n = n
        self.dim = dim
        self.radius = radius
        self.max_neighbors = max_neighbors
        self.device = device
        self._F = F
        table_bits = max(4, (2 * n - 1).bit_length())
        self.table_size = 1 << table_bits
        self._table_bits = table_bits
        self._mask = wp.uint32(self.table_size - 1)
        self._inv_cell = F(1.0 / radius)
        self._radius_sq = F(radius * radius)
        self.keys = wp.zeros(2 * n, dtype=wp.int32, device=device)
        self.sorted_index = wp.zeros(2 * n, dtype=wp.int32, device=device)
        self.cell_start = wp.zeros(self.table_size, dtype=wp.int32, device=device)
        self.cell_end = wp.zeros(self.table_size, dtype=wp.int32, device=device)
        self.count = wp.zeros(n, dtype=wp.int32, device=device)
        self.index = wp.zeros((n, max_neighbors), dtype=wp.int32, device=device)
        self.overflow = wp.zeros(1, dtype=wp.int32, device=device)
        self._k = _kernels(dim, F)

    def build(self, x: wp.array) -> None:
        """Rebuild from positions ``x`` (n,) vec3. Launches only; no allocation, no host copy."""
        bin_particles, clear_table, find_cell_ranges, collect = self._k
        n, dev = self.n, self.device
        wp.launch(bin_particles, n, inputs=[x, self._inv_cell, self._mask], outputs=[self.keys, self.sorted_index], device=dev)
        wp.utils.radix_sort_pairs(self.keys, self.sorted_index, n, end_bit=self._table_bits)
        wp.launch(clear_table, self.table_size, outputs=[self.cell_start, self.cell_end], device=dev)
        wp.launch(find_cell_ranges, n, inputs=[self.keys, n], outputs=[self.cell_start, self.cell_end], device=dev)
        wp.launch(
            collect,
            n,
            inputs=[x, self.sorted_index, self.cell_start, self.cell_end, self._inv_cell, self._radius_sq,
                    self._mask, self.max_neighbors],
            outputs=[self.count, self.index, self.overflow],
            device=dev,
        )
