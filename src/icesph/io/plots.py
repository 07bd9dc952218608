"""Plots written at the end of a run: each probe against its reference, and the energies."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

__all__ = ["plot_run"]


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
        fig.tight_layout()
        path = out_dir / f"{probe.name}.png"
        fig.savefig(path, dpi=120)
        plt.close(fig)
        written.append(path)
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, series["kinetic_energy"], label="kinetic")
    ax.plot(t, series["strain_energy"], label="strain")
    ax.plot(t, series["kinetic_energy"] + series["strain_energy"], "k", lw=1, label="total")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("energy [J] (per metre in 2D)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    path = out_dir / "energy.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    written.append(path)
    return written
