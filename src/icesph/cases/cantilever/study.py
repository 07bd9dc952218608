"""Validation studies of the cantilever as a 3D strip, writing their table into docs/results/ with the command.

``python -m icesph.cases.cantilever.study strip [--spacings 0.04 0.025]``: the strip 0.2 m wide (free sides)
against the Timoshenko modal solution with the plane-stress modulus: the free period after the load is
released (zero crossings from 0.5 to 1.6 s), the largest tip deflection while loaded, and the L2 error
over the first two periods (the 2D check's measure; its bound there is 0.03).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from ...analysis import oscillation_period, relative_l2
from ...config import load_case
from ..studies import RESULTS, completed_run, write_table
from . import STRIP, _beam
from .reference import timoshenko_first_period, timoshenko_tip_deflection


def strip(spacings, out_root: Path, results: Path) -> Path:
    rows = []
    for dx in spacings:
        cfg = load_case("cantilever", STRIP + [f"numerics.spacing={dx!r}", "time.end_time=1.6",
                                               "time.snapshot_interval=0.8"])
        series = completed_run(cfg, out_root / f"dx{dx:g}")
        beam = _beam(cfg)
        t, y = series["time"], series["tip_y"]
        ref = timoshenko_tip_deflection(t, **beam)
        free = t > cfg.setup.load_duration
        period = oscillation_period(t[free], y[free]) / oscillation_period(t[free], ref[free]) - 1.0
        loaded = t <= cfg.setup.load_duration
        amplitude = np.max(y[loaded]) / np.max(ref[loaded]) - 1.0
        geometry = {k: beam[k] for k in ("length", "thickness", "density", "youngs_modulus", "poisson_ratio")}
        window = t <= 2.0 * timoshenko_first_period(**geometry, plane_stress=True)
        l2 = relative_l2(y[window], ref[window])
        n = round(cfg.setup.thickness / dx)
        rows.append([f"{dx:g}", f"{n} x {round(cfg.setup.width / dx)}", f"{period:+.4f}", f"{amplitude:+.4f}",
                     f"{l2:.4f}"])
    return write_table(
        results / "cantilever_strip.md", "icesph.cases.cantilever.study",
        "The cantilever (L = 2 m, H = 0.2 m, E = 1e8 Pa, nu = 0.3, hourglass control zeta = 2) as a 3D strip "
             "0.2 m wide with free sides, tip load 1000 N/m for 0.5 s, against the Timoshenko modal solution with "
        "the plane-stress modulus E (plane strain, the 2D case's, would shorten the period by 4.8%).",
        ["dx [m]", "particles through H x across", "free period error", "loaded peak error", "L2 over two periods"],
        rows)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m icesph.cases.cantilever.study")
    parser.add_argument("study", choices=["strip"])
    parser.add_argument("--spacings", nargs="*", type=float, default=[0.04, 0.025])
    parser.add_argument("--out", default="runs/cantilever-strip")
    args = parser.parse_args(argv)
    print(strip(args.spacings, Path(args.out), RESULTS))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
