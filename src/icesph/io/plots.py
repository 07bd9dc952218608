"""Plots written at the end of a run: each probe against its reference, and the energies."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

__all__ = ["plot_run", "plot_plastic_strain", "save_figure", "plt"]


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
