"""Long validation runs of the shipped cases (not tests): resolution studies that write their tables.

    python -m icesph.cases.validation plate-convergence [--spacings 0.004 0.002 0.001] [--out DIR]
    python -m icesph.cases.validation cantilever-convergence [--spacings 0.05 0.04 0.025 0.02] [--out DIR]
    python -m icesph.cases.validation bending-rate [--spacings 0.00875] [--speeds 0.1 0.05 0.02 0.01 0.005]

Each writes ``<study>.csv`` and ``<study>.md`` (default folder: ``docs/results``) with the command line
that produced them, so the docs quote measured numbers only.
"""

from __future__ import annotations

import argparse
import shlex
import sys
import tempfile
from pathlib import Path

from ..analysis import oscillation_period, relative_l2
from ..config import load_case
from ..run import run_case

__all__ = ["plate_convergence", "cantilever_convergence", "bending_rate"]


def _write(out: Path, name: str, header: list[str], rows: list[list], note: str) -> None:
    out.mkdir(parents=True, exist_ok=True)
    cmd = "python -m icesph.cases.validation " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    (out / f"{name}.csv").write_text(",".join(header) + "\n" + "\n".join(",".join(f"{v}" for v in r) for r in rows) + "\n")
    md = [f"Produced by `{cmd}`.", "", note, "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    md += ["| " + " | ".join(f"{v:.5g}" if isinstance(v, float) else str(v) for v in r) + " |" for r in rows]
    (out / f"{name}.md").write_text("\n".join(md) + "\n")
    print("\n".join(md))


def plate_convergence(spacings, out: Path, velocity_fraction: float, end_time: float, device: str) -> None:
    from .oscillating_plate import theory_period

    rows = []
    for dx in spacings:
        cfg = load_case("oscillating-plate", [f"numerics.spacing={dx}", f"time.end_time={end_time}",
                                              f"setup.velocity_fraction={velocity_fraction}",
                                              "time.snapshot_interval=1.0"])
        with tempfile.TemporaryDirectory() as tmp:
            res = run_case(cfg, Path(tmp) / "r", device=device, progress=False, plots=False)
        period = oscillation_period(res.series["time"], res.series["tip_y"])
        ref = theory_period(cfg)
        rows.append([dx, round(cfg.setup.thickness / dx), res.summary["particles"], period, ref,
                     (period - ref) / ref, res.summary["wall_seconds"]])
    _write(out, f"plate_convergence_vf{velocity_fraction:g}",
           ["dx [m]", "particles through H", "particles", "period [s]", "thin-plate period [s]", "relative error",
            "wall [s]"], rows,
           f"Oscillating plate, V_f = {velocity_fraction:g}, simulated {end_time:g} s, shipped numerics otherwise.")


def cantilever_convergence(spacings, out: Path, device: str) -> None:
    from .cantilever.reference import tip_deflection

    rows = []
    for dx in spacings:
        cfg = load_case("cantilever", [f"numerics.spacing={dx}", "time.snapshot_interval=2.0"])
        with tempfile.TemporaryDirectory() as tmp:
            res = run_case(cfg, Path(tmp) / "r", device=device, progress=False, plots=False)
        s, m = cfg.setup, cfg.material
        t, y = res.series["time"], res.series["tip_y"]
        ref = tip_deflection(t, length=s.length, thickness=s.thickness, density=m.density,
                             youngs_modulus=m.youngs_modulus, poisson_ratio=m.poisson_ratio, load=s.tip_load,
                             duration=s.load_duration)
        rows.append([dx, round(s.thickness / dx), res.summary["solid_particles"], relative_l2(y, ref),
                     res.summary["wall_seconds"]])
    _write(out, "cantilever_convergence", ["dx [m]", "particles through H", "N (solid particles)",
                                           "Er_p over 0-2 s", "wall [s]"], rows,
           "Cantilever (paper Sec. 5.1, Fig. 5): Er_p = sqrt(sum (h - h0)^2) / sqrt(sum h0^2) of the tip deflection "
           "against the Euler-Bernoulli modal solution, t in [0, 2] s.")


def bending_rate(spacings, speeds, travel: float, out: Path, device: str) -> None:
    """Three-point bending at several loading speeds (and spacings): peak flexural stress, initial slope
    against Timoshenko, where the crack starts and whether the beam ends in two pieces."""
    from . import three_point_bending as tpb
    from ..materials import material_from_config

    rows = []
    for dx in spacings:
        for speed in speeds:
            ramp = min(0.002, 0.1 * travel / speed)
            cfg = load_case("three-point-bending", [
                f"numerics.spacing={dx}", f"setup.load_speed={speed}", f"setup.ramp_time={ramp}",
                f"time.end_time={ramp + travel / speed}", f"time.output_interval={travel / speed / 400}",
                f"time.snapshot_interval={travel / speed / 8}",
            ])
            with tempfile.TemporaryDirectory() as tmp:
                res = run_case(cfg, Path(tmp) / "r", device=device, progress=False, plots=False)
                checks = {c.name: c for c in tpb.check(Path(tmp) / "r", res.series, cfg)}
            stiffness, peak = tpb.initial_stiffness(res.series, cfg)
            sigma = tpb.flexural_stress(res.series, cfg)
            k = int(sigma.argmax())
            mat = material_from_config(cfg.material)
            start = tpb.crack_start(res.series, cfg, mat.softened_strain)
            _, h, xc = tpb._geometry(cfg)
            rows.append([dx, round(h / dx), speed, sigma[k], tpb.deflection(res.series)[k],
                         stiffness * tpb.compliance(cfg), (start[1] - xc) / dx if start else float("nan"),
                         start[2] / dx if start else float("nan"), checks["pieces at the end [-]"].measured,
                         res.summary["steps"], res.summary["wall_seconds"]])
    _write(out, "bending_rate", ["dx [m]", "particles through H", "load speed [m/s]", "peak flexural stress [Pa]",
                                 "deflection at peak [m]", "initial slope / Timoshenko", "crack start (x - xc)/dx",
                                 "crack start y/dx", "pieces", "steps", "wall [s]"], rows,
           "Three-point bending (paper Sec. 5.2) at several speeds of the upper bearing, each run to "
           f"{travel * 1e3:g} mm of bearing travel, shipped case otherwise. The paper's speed is 0.00015 m/s.")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("study", choices=["plate-convergence", "cantilever-convergence", "bending-rate"])
    p.add_argument("--speeds", nargs="+", type=float)
    p.add_argument("--travel", type=float, default=0.0009, help="bending-rate: bearing travel [m]")
    p.add_argument("--spacings", nargs="+", type=float)
    p.add_argument("--velocity-fraction", type=float, default=0.005)
    p.add_argument("--end-time", type=float, default=0.62)
    p.add_argument("--device", default="cpu")
    p.add_argument("--out", default="docs/results")
    a = p.parse_args(argv)
    if a.study == "plate-convergence":
        plate_convergence(a.spacings or [0.004, 0.002, 0.001], Path(a.out), a.velocity_fraction, a.end_time, a.device)
    elif a.study == "bending-rate":
        bending_rate(a.spacings or [0.00875], a.speeds or [0.1, 0.05, 0.02, 0.01, 0.005], a.travel, Path(a.out),
                     a.device)
    else:
        cantilever_convergence(a.spacings or [0.05, 0.04, 0.025, 0.02], Path(a.out), a.device)
    return 0


if __name__ == "__main__":
    sys.exit(main())
