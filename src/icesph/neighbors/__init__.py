"""Neighbour search: a hashed cell list rebuilt as the particles move, and the per-particle list built from it."""

from .cell_list import NeighborList, neighbor_kernels

__all__ = ["NeighborList", "neighbor_kernels"]
