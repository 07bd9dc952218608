"""Plots written at the end of a run: each probe against its reference, and the energies."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

__all__ = ["plot_run", "plot_plastic_strain", "plot_sheet", "save_figure", "plt"]


def save_figure(fig, path: str | Path, dpi: int = 120) -> Path:
    """Lay out, write and close ``fig``; returns ``path``."""
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return Path(path)


def plot_run(out_dir: str | Path, series: dict[str, np.ndarray], probes, reference=None, reference_label="reference"):
    out_dir = Path(out_dir)
    t = series["time"]
    written = []
    ref = reference(t) if reference is not None else {}
    for probe in probes:
        fig, ax = plt.subplots(figsize=(7, 4))
        ax.plot(t, series[probe.name], label="icesph", lw=1.5)
        if probe.name in ref:
            ax.plot(t, ref[probe.name], "--", label=reference_label, lw=1.2)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"{probe.name} [m]")
        ax.grid(alpha=0.3)
        ax.legend()
        written.append(save_figure(fig, out_dir / f"{probe.name}.png"))
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, series["kinetic_energy"], label="kinetic")
    ax.plot(t, series["strain_energy"], label="strain")
    ax.plot(t, series["kinetic_energy"] + series["strain_energy"], "k", lw=1, label="total")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("energy [J] (per metre in 2D)")
    ax.grid(alpha=0.3)
    ax.legend()
    written.append(save_figure(fig, out_dir / "energy.png"))
    return written


def plot_plastic_strain(run_dir: str | Path, softened_strain: float, figsize=(10, 2.6), xlim=None,
                        water_level: float | None = None) -> Path | None:
    """``plastic_strain.png``: the last snapshot's particles, ice coloured by accumulated plastic strain (the
    colour saturates where the cohesion has reached c_R), bodies grey. Returns the path, None without a
    snapshot."""
    import h5py

    run_dir = Path(run_dir)
    snaps = sorted((run_dir / "snapshots").glob("snap_*.h5"))
    if not snaps:
        return None
    with h5py.File(snaps[-1], "r") as f:
        x, body, eps = f["position"][...], f["body"][...], f["plastic_strain"][...]
        time = float(f.attrs["time"])
    ice = body < 0
    fig, ax = plt.subplots(figsize=figsize)
    ax.scatter(x[~ice, 0], x[~ice, 1], s=2, c="0.6")
    sc = ax.scatter(x[ice, 0], x[ice, 1], s=3, c=eps[ice], cmap="inferno_r", vmin=0,
                    vmax=min(softened_strain, max(1e-12, float(eps[ice].max()))))
    fig.colorbar(sc, ax=ax, label="accumulated plastic strain [-]")
    if water_level is not None:
        ax.axhline(water_level, color="tab:blue", lw=0.6)
    ax.set_aspect("equal")
    if xlim is not None:
        ax.set_xlim(*xlim)
    ax.set_title(f"t = {time:.4g} s")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    return save_figure(fig, run_dir / "plastic_strain.png", dpi=150)


def plot_sheet(run_dir: str | Path, field: str = "deflection", up: int = 2, softened_strain: float | None = None,
               bodies: bool = True, name: str | None = None, snapshot: str | Path | None = None,
               xlim=None, ylim=None, section: float | None = None) -> Path | None:
    """``sheet_<field>.png`` for a 3D sheet: a plan view (the top particle of each column of ice, coloured by
    ``field``) above a side view (the ice within one spacing of the section through the sheet's centre,
    across the first horizontal axis), from the last snapshot; bodies in grey. ``field``: ``"deflection"``
    (the displacement along ``up`` [m]) or ``"plastic_strain"`` (saturating at ``softened_strain``).
    ``snapshot``: that file instead of the last; ``xlim``, ``ylim``: the plan view's window [m]; ``section``:
    where the side view cuts (default: the centre of the ice's initial extent, which particles thrown far from
    the sheet do not move). Returns the path, None without a snapshot."""
    import h5py

    run_dir = Path(run_dir)
    snaps = sorted((run_dir / "snapshots").glob("snap_*.h5"))
    if not snaps and snapshot is None:
        return None
    with h5py.File(snapshot if snapshot is not None else snaps[-1], "r") as f:
        x, body = f["position"][...], f["body"][...]
        displacement = f["displacement"][...] if "displacement" in f else None
        values = f["displacement"][:, up] if field == "deflection" else f["plastic_strain"][...]
        time = float(f.attrs["time"])
    a, b = [k for k in range(3) if k != up]
    ice = body < 0
    xi, vi = x[ice], values[ice]
    if field == "deflection":
        lim = max(1e-30, float(np.abs(vi).max()))
        cmap, vmin, vmax, label = "coolwarm", -lim, lim, f"displacement along {'xyz'[up]} [m]"
    else:
        top = softened_strain if softened_strain is not None else float(vi.max())
        cmap, vmin, vmax, label = "inferno_r", 0.0, max(1e-12, min(top, float(vi.max()))), "accumulated plastic strain [-]"
    order = np.argsort(xi[:, up])  # draw the highest last: the plan view shows each column's top
    fig, (ax_plan, ax_side) = plt.subplots(2, 1, figsize=(9, 9), gridspec_kw={"height_ratios": [3, 1.2]})
    if bodies and (~ice).any():
        ax_plan.scatter(x[~ice, a], x[~ice, b], s=1, c="0.75")
    sc = ax_plan.scatter(xi[order, a], xi[order, b], s=2, c=vi[order], cmap=cmap, vmin=vmin, vmax=vmax)
    fig.colorbar(sc, ax=ax_plan, label=label)
    ax_plan.set_aspect("equal")
    if xlim is not None:
        ax_plan.set_xlim(*xlim)
    if ylim is not None:
        ax_plan.set_ylim(*ylim)
    ax_plan.set_xlabel(f"{'xyz'[a]} [m]")
    ax_plan.set_ylabel(f"{'xyz'[b]} [m]")
    ax_plan.set_title(f"plan view, t = {time:.4g} s")
    x0 = x[ice, b] - (displacement[ice, b] if displacement is not None else 0.0)  # the initial lattice
    if section is None:
        centre = 0.5 * (x0.min() + x0.max())
        centre = 0.0 if abs(centre) < 1e-12 else centre
    else:
        centre = float(section)
    spacing = np.median(np.diff(np.unique(np.round(x0, 9)))) if len(xi) > 1 else 1.0
    cut = np.abs(x[:, b] - centre) < spacing
    if bodies:
        ax_side.scatter(x[cut & ~ice, a], x[cut & ~ice, up], s=2, c="0.6")
    ax_side.scatter(x[cut & ice, a], x[cut & ice, up], s=3, c=values[cut & ice], cmap=cmap, vmin=vmin, vmax=vmax)
    ax_side.set_xlabel(f"{'xyz'[a]} [m]")
    ax_side.set_ylabel(f"{'xyz'[up]} [m]")
    ax_side.set_title(f"side view: section {'xyz'[b]} = {centre:.3g} m (vertical scale exaggerated)")
    return save_figure(fig, run_dir / (name or f"sheet_{field}.png"), dpi=130)
