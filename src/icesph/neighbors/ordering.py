"""Orders of particles in space: Morton (Z-order) codes of their cells, on the host.

Particles that are close in space and close in memory share cache lines on a CPU and coalesce on a GPU.
:func:`morton_order` gives the permutation that sorts points by the Morton code of their cell (side
``cell``): the cells of a 2x2x2 block first, then the next block, recursively, so a neighbourhood stays
within a few stretches of memory whatever the body's shape. :func:`cell_slot_order` is the order of the
neighbour search's own cell table (:mod:`icesph.neighbors.cell_list`): what reordering the particles by the
table at a rebuild would give.
"""

from __future__ import annotations

import numpy as np

__all__ = ["cell_slot_order", "morton_codes", "morton_order"]

_BITS = 21  # per axis: 3 x 21 = 63 bits


def _spread(v: np.ndarray) -> np.ndarray:
    """Put bit k of each (21-bit) value at bit 3k."""
    v = v.astype(np.uint64) & np.uint64(0x1FFFFF)
    v = (v | (v << np.uint64(32))) & np.uint64(0x1F00000000FFFF)
    v = (v | (v << np.uint64(16))) & np.uint64(0x1F0000FF0000FF)
    v = (v | (v << np.uint64(8))) & np.uint64(0x100F00F00F00F00F)
    v = (v | (v << np.uint64(4))) & np.uint64(0x10C30C30C30C30C3)
    v = (v | (v << np.uint64(2))) & np.uint64(0x1249249249249249)
    return v


def morton_codes(x: np.ndarray, cell: float) -> np.ndarray:
    """The Morton code (uint64) of the cell of side ``cell`` that holds each point of ``x`` (n, 3) [m]."""
    x = np.asarray(x, dtype=np.float64)
    c = np.floor((x - x.min(axis=0)) / cell).astype(np.int64)
    if c.size and c.max() >= 1 << _BITS:
        raise ValueError(f"the points span more than {1 << _BITS} cells of {cell!r} m along an axis")
    return _spread(c[:, 0]) | (_spread(c[:, 1]) << np.uint64(1)) | (_spread(c[:, 2]) << np.uint64(2))


def morton_order(x: np.ndarray, cell: float) -> np.ndarray:
    """The permutation (int64) that puts the points of ``x`` in the Morton order of their cells; points of
    one cell keep their order (a stable sort)."""
    return np.argsort(morton_codes(x, cell), kind="stable")


def cell_slot_order(x: np.ndarray, cell: float, table_bits: int) -> np.ndarray:
    """The permutation (int64) that sorts the points of ``x`` by the slot of their cell (side ``cell``) in a
    cell table of ``2**table_bits`` slots, with the hash of :func:`icesph.neighbors.access.cell_funcs`, and
    by index within a slot, as the search's radix sort orders them."""
    c = np.floor(np.asarray(x, dtype=np.float64) / cell).astype(np.int64).astype(np.uint32)
    from .access import HASH_X, HASH_Y, HASH_Z

    h = (c[:, 0] * np.uint32(HASH_X)) ^ (c[:, 1] * np.uint32(HASH_Y)) ^ (c[:, 2] * np.uint32(HASH_Z))
    return np.argsort(h & np.uint32((1 << table_bits) - 1), kind="stable")
