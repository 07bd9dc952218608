r"""Time-averaged ice loads on a body, from the snapshots' ``ice_impulse``.

A snapshot holds each body particle's impulse from the ice since ``ice_impulse_since`` (its attribute); the
mean ice force on a particle between two snapshots with the same origin is the difference of the impulses
over the time between them (:func:`mean_forces`), the same impulses that make the body's force in
timeseries.csv, so the particles' mean forces add up to the mean of the body's rows over that time.

A pressure map seen along an axis (:func:`projected_pressure`): in each square cell of side ``c`` of the
view's plane, the pressure on the part of the surface that the cell covers,

.. math:: p = \frac{1}{c^2} \sum_{d \in \text{cell}} (-F_d\cdot n_d)\, |n_{d,a}|,

with the outward normal :math:`n_d` and its component :math:`n_{d,a}` along the view's axis: the surface
over a cell has the area :math:`c^2 / |n_a|`. The dummy particles lie in layers under the surface; a cell
collects every layer below it, so the map is the load through the surface, not a particle's share of it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["mean_forces", "projected_pressure"]


def mean_forces(run_dir, start: float, end: float, body: str, default_index: int | None = None) -> dict | None:
    """The mean ice force on each particle of the body named ``body`` [N] between the first snapshot at or
    after ``start`` and the last at or before ``end`` [s] whose impulses count from the same time: ``{"first",
    "last"`` (their times), ``"x0"`` (k, 3) the particles' positions at t = 0, ``"force"`` (k, 3)``}``; None
    where fewer than two such snapshots exist (or they hold no ``ice_impulse``). ``default_index``: the
    body's index in snapshots written before they named their bodies."""
    import h5py

    from ..io.snapshots import body_index

    found = []
    for path in sorted((Path(run_dir) / "snapshots").glob("snap_*.h5")):
        with h5py.File(path, "r") as f:
            t = float(f.attrs["time"])
            if start - 1e-9 <= t <= end + 1e-9 and "ice_impulse" in f:
                found.append((t, float(f.attrs.get("ice_impulse_since", 0.0)), path))
    if len(found) < 2:
        return None
    last = found[-1]
    same = [f for f in found if f[1] == last[1]]
    if len(same) < 2:
        return None
    first = same[0]
    with h5py.File(first[2], "r") as a, h5py.File(last[2], "r") as b:
        mine = b["body"][...] == body_index(b, body, default_index)
        x0 = (b["position"][...] - b["displacement"][...])[mine]
        force = (b["ice_impulse"][...][mine] - a["ice_impulse"][...][mine]) / (last[0] - first[0])
    return {"first": first[0], "last": last[0], "x0": x0, "force": force}


def projected_pressure(coords: np.ndarray, force: np.ndarray, normal: np.ndarray, axis: int, cell: float,
                       lo, hi, sides: int = 1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The mean pressure [Pa] on a surface seen along ``axis`` (0, 1, 2), on a grid of square cells of side
    ``cell`` [m] that covers ``lo`` to ``hi`` (the view plane's two coordinates; the last cell may reach past
    ``hi``); ``coords`` (k, 2): the particles'
    positions in that plane, ``force`` (k, 3): the ice's force on each [N], ``normal`` (k, 3): its outward
    unit normal. ``sides``: how many surfaces the view folds onto each other (2 for the two sides of a
    symmetric hull seen from the side: their mean). Returns (edges along the first coordinate, edges along
    the second, pressure (cells, cells), nan where no particle is)."""
    coords, force, normal = (np.asarray(a, float) for a in (coords, force, normal))
    e0, e1 = (a + cell * np.arange(int(np.ceil((b - a) / cell - 1e-9)) + 1) for a, b in zip(lo, hi))
    push = -np.einsum("ij,ij->i", force, normal) * np.abs(normal[:, axis])
    total, _, _ = np.histogram2d(coords[:, 0], coords[:, 1], bins=(e0, e1), weights=push)
    count, _, _ = np.histogram2d(coords[:, 0], coords[:, 1], bins=(e0, e1))
    p = total / (cell * cell * sides)
    p[count == 0] = np.nan
    return e0, e1, p
