"""Time integration: the velocity-Verlet step that ties neighbour search, SPH operators and materials together."""

from .solver import Solver, SolverOptions, stable_time_step

__all__ = ["Solver", "SolverOptions", "stable_time_step"]
