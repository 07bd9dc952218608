"""What a run measures beside the particles' state at a case's request: probes, force zones and monitors.
The diagnostics (:mod:`icesph.diagnostics`) take them; a case's build returns them
(:class:`icesph.cases.common.CaseBuild`)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["Probe", "ForceZone", "Monitor"]


@dataclass(frozen=True)
class Probe:
    """A material-point probe: the displacement component ``component`` (0, 1, 2 for x, y, z) [m] of the
    material point that starts at ``point`` [m], interpolated from the solid particles around it."""

    name: str
    point: tuple[float, float, float]
    component: int


@dataclass(frozen=True)
class ForceZone:
    """A part of a body whose share of the body's ice force is recorded on its own: ``<name>_fx, _fy``
    (``_fz``) in timeseries.csv, the mean ice force on the zone's particles since the previous sample [N],
    measured exactly as the body's (:mod:`icesph.bodies.forces`), so zones that partition the body add up to
    its force. ``select(x0, normal)`` gets the body's particles' positions at t = 0 and their outward normals
    (each (k, 3); the normals are zero for a body whose contact is ``"paper"``) and returns the zone's particles
    as a bool mask (k,). A zone that selects no particle records zero (a run that keeps only part of a body)."""

    name: str
    body: str
    select: Callable[[np.ndarray, np.ndarray], np.ndarray]


class Monitor:
    """A case's own measurement, taken at every output step on the host and written to timeseries.csv.

    ``columns``: the names it writes; ``sample(arrays)`` gets the solid's state as numpy arrays
    (``x``, ``v``, ``eps_p``, ``stress``, each indexed like the solid particles, and the state's ``time`` [s]; with water particles also
    ``water_x``, ``water_v``, ``water_rho``, ``water_p`` (their pressure), ``water_mass``, and the bodies'
    particles' ``body_x`` with their body indices ``body``) and returns one float per column. Keep it a function of the state alone: a resumed run then writes the same rows (events are
    found afterwards, from the columns)."""

    columns: list[str] = []

    def sample(self, arrays: dict) -> dict[str, float]:  # pragma: no cover - interface
        raise NotImplementedError
