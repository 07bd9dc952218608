"""Validation studies of the floating plate, each writing its table into docs/results/ with its command.

``python -m icesph.cases.floating_plate.study convergence [--spacings 0.02,0.013333,0.01]``: the settled
deflection at 0, l and 2l against the infinite plate with shear (Mindlin) and without (Kelvin) at two,
three and four particles through the thickness.
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

from ...config import load_case
from ..studies import RESULTS, completed_run, write_table
from . import _kirchhoff, _mindlin, reference


def convergence(spacings, out_root: Path, results: Path, extra=()) -> Path:
    rows = []
    for dx in spacings:
        cfg = load_case("floating-plate", [f"numerics.spacing={dx!r}", *extra])
        out = out_root / f"dx{dx:g}"
        series = completed_run(cfg, out)
        wall = json.loads((out / "summary.json").read_text())["wall_seconds"]
        ref, mind, thin = reference(cfg), _mindlin(cfg), _kirchhoff(cfg)
        row = {"dx [m]": dx, "particles through h": round(cfg.setup.thickness / dx)}
        for name in ref["probes"]:
            w = -float(series[f"uz_{name}"][-1])
            row[f"w({name}) [m]"] = f"{w:.5g}"
            row[f"err({name}) Mindlin"] = f"{(w - mind[name]) / mind[name]:+.4f}"
            row[f"err({name}) Kelvin"] = f"{(w - thin[name]) / thin[name]:+.4f}"
        row["wall [s]"] = f"{wall:.0f}"
        rows.append(row)
    results.mkdir(parents=True, exist_ok=True)
    with open(results / "floating_plate_convergence.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    ref = reference(load_case("floating-plate"))
    return write_table(
        results / "floating_plate_convergence.md", "icesph.cases.floating_plate.study",
        "Floating plate (case floating-plate, 3D) under a 1.92 N load on the central columns, settled over "
        f"0.8 s; l = {ref['length']:.4g} m, R = 6 l. Relative error at each point against the infinite plate on a "
        "Winkler foundation k = rho_w g with shear deformation (Mindlin, Hankel transform; the check's reference) "
        "and without (thin plate, Kelvin functions).", list(rows[0]), [list(r.values()) for r in rows])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m icesph.cases.floating_plate.study")
    parser.add_argument("study", choices=["convergence"])
    parser.add_argument("--spacings", default="0.02,0.013333,0.01")
    parser.add_argument("--out", default="runs/floating-plate-convergence")
    parser.add_argument("--set", action="append", default=[])
    args = parser.parse_args(argv)
    spacings = [float(v) for v in args.spacings.split(",")]
    print(convergence(spacings, Path(args.out), RESULTS, args.set))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
