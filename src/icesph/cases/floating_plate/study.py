"""Validation studies of the floating plate, each writing its table into docs/results/ with its command.

``python -m icesph.cases.floating_plate.study convergence [--spacings 0.02,0.013333,0.01]``: the settled
deflection at 0, l and 2l against the infinite plate with shear (Mindlin) and without (Kelvin) at two,
three and four particles through the thickness.
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
from pathlib import Path

from ...config import load_case
from ...io.timeseries import read_timeseries
from ...run import run_case
from . import _kirchhoff, _mindlin, reference

RESULTS = Path(__file__).resolve().parents[4] / "docs" / "results"


def convergence(spacings, out_root: Path, results: Path, extra=()) -> Path:
    rows = []
    for dx in spacings:
        cfg = load_case("floating-plate", [f"numerics.spacing={dx!r}", *extra])
        out = out_root / f"dx{dx:g}"
        series = None
        if (out / "summary.json").is_file() and (out / "case.toml").is_file():
            import json

            summary = json.loads((out / "summary.json").read_text())
            if summary.get("status") == "completed" and load_case(out / "case.toml") == cfg:
                series, wall = read_timeseries(out / "timeseries.csv"), summary["wall_seconds"]
        if series is None:
            t0 = time.perf_counter()
            result = run_case(cfg, out, overwrite=True, progress=False)
            series, wall = result.series, time.perf_counter() - t0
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
    lines = [f"Produced by `python -m icesph.cases.floating_plate.study {' '.join(sys.argv[1:])}`.".replace("  ", " "), "",
             "Floating plate (case floating-plate, 3D) under a 1.92 N load on the central columns, settled over "
             f"0.8 s; l = {ref['length']:.4g} m, R = 6 l. Relative error at each point against the infinite "
             "plate on a Winkler foundation k = rho_w g with shear deformation (Mindlin, Hankel transform; the "
             "check's reference) and without (thin plate, Kelvin functions).", "",
             "| " + " | ".join(rows[0]) + " |", "|" + "---|" * len(rows[0])]
    lines += ["| " + " | ".join(str(v) for v in r.values()) + " |" for r in rows]
    path = results / "floating_plate_convergence.md"
    path.write_text("\n".join(lines) + "\n")
    return path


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
