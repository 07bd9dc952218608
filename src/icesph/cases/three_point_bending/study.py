"""Validation studies of the three-point bend in 3D, each writing its table into docs/results/ with its command.

``python -m icesph.cases.three_point_bending.study bearings [--width 0.035]``: the quick bend in 3D (free
sides) with the bearings built in (rings of particles on cylinders) and as meshed cylinders filled by signed
distance: the initial slope against plane-stress Timoshenko, the peak flexural stress, the crack, and the
differences between the two.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ...config import load_case
from ..studies import RESULTS, completed_run, write_table
from . import QUICK, check, compliance, flexural_stress, initial_stiffness


def bearings(width: float, out_root: Path, results: Path) -> Path:
    rows, got = [], {}
    for shape in ("disc", "mesh"):
        cfg = load_case("three-point-bending", QUICK + ["case.dimension=3", f"setup.width={width!r}",
                                                        f'setup.bearing_shape="{shape}"'])
        out = out_root / shape
        series = completed_run(cfg, out)
        slope, _ = initial_stiffness(series, cfg)
        peak = float(flexural_stress(series, cfg).max())
        checks = {c.name: c for c in check(out, series, cfg)}
        got[shape] = (slope, peak)
        rows.append([shape, f"{slope:.5g}", f"{slope * compliance(cfg):.4f}", f"{peak:.5g}",
                     f"{checks['crack position at the end x0 [m]'].measured:.4g}",
                     f"{checks['pieces at the end [-]'].measured:g}"])
    d_slope = got["mesh"][0] / got["disc"][0] - 1.0
    d_peak = got["mesh"][1] / got["disc"][1] - 1.0
    return write_table(
        results / "bend_3d_bearings.md", "icesph.cases.three_point_bending.study",
        f"The quick three-point bend (H/8, 0.02 m/s) in 3D, {width:g} m wide with free sides, beam theory in plane "
        "stress. Bearings as built-in cylinders (rings of particles) and as meshed cylinders (128 sides, filled on "
        "the lattice by signed distance).",
        ["bearings", "initial slope [N/m^2]", "slope / Timoshenko", "peak flexural stress [Pa]", "crack x0 [m]",
         "pieces"], rows, [f"Mesh against built-in: slope {d_slope:+.2%}, peak {d_peak:+.2%}."])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m icesph.cases.three_point_bending.study")
    parser.add_argument("study", choices=["bearings"])
    parser.add_argument("--width", type=float, default=0.035)
    parser.add_argument("--out", default="runs/bend-3d")
    args = parser.parse_args(argv)
    print(bearings(args.width, Path(args.out), RESULTS))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
