"""Studies of the hydrostatic tank (``icesph study hydrostatic-tank NAME``; :mod:`icesph.cases.studies`).

``kernels [--set KEY=VALUE]``: the tank at rest with the water's pair kernel and smoothing length varied
(``water.kernel``, ``water.h_over_dx``), each checked as the case is: which of them keeps a square lattice of
water under pressure at rest (``hydrostatic_tank_kernels``).

``coarse-floe``: a floe 40 mm thick laid at its draft on water at rest, with the water at the ice's spacing
and at twice it, in 2D (the quick tank) and in 3D (the 3D tank): whether it stays at its draft where the
water's kernel reaches past the floe's top, as the 3D cases' default spacing ratio makes it
(``hydrostatic_tank_coarse_floe``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ...config import load_case
from ..studies import Study, completed_run, study_main, write_table
from .case import check

CASE = "hydrostatic-tank"

#: (kernel, h / dx) of the study
VARIANTS = (("cubic-spline", 1.3), ("cubic-spline", 1.6), ("wendland-c2", 1.3), ("wendland-c2", 2.0))


def kernels(results: Path, runs: Path, device: str = "cpu", extra=()) -> Path:
    rows = []
    for kernel, hdx in VARIANTS:
        cfg = load_case(CASE, [f'water.kernel="{kernel}"', f"water.h_over_dx={hdx}", *extra])
        res = completed_run(cfg, runs / f"{kernel}_{hdx:g}", device=device)
        got = {c.name: c for c in check(res.out_dir, res.series, cfg)}
        speed = got["largest speed, 2nd half [m/s]"]
        pressure = got["bottom pressure [Pa]"]
        rows.append([kernel, f"{hdx:g}", f"{speed.measured:.3g}", "PASS" if speed.passed else "FAIL",
                     f"{pressure.measured / pressure.reference - 1:+.4f}", f"{res.summary['wall_seconds']:.0f}"])
    return write_table(
        results / "hydrostatic_tank_kernels.md",
        "The 2D hydrostatic tank (1 m wide, 0.5 m deep, 2 s) with each pair kernel and smoothing length of the "
        "water; the largest speed over the run's second half against the case's bound, 1e-3 sqrt(g d) = "
        "0.00221 m/s, and the bottom pressure against rho g d.",
        ["kernel", "h / dx", "largest speed, 2nd half [m/s]", "bound", "bottom pressure / rho g d - 1", "wall [s]"],
        rows)


#: (dimension, the ice's spacing [m], the water's over it) of the coarse-floe study
FLOES = ((2, 0.01, 1), (2, 0.01, 2), (2, 0.005, 2), (3, 0.01, 2))
FLOE_ICE = ["setup.floe_thickness=0.04",
            'material={model = "elastic", density = 900.0, youngs_modulus = 1.0e6, poisson_ratio = 0.3}']


def coarse_floe(results: Path, runs: Path, device: str = "cpu") -> Path:
    from .case import QUICK

    rows = []
    for dim, dx, ratio in FLOES:
        if dim == 2:
            cfg = load_case(CASE, QUICK + FLOE_ICE + ["setup.floe_width=0.2", "time.snapshot_interval=0.4",
                                                      f"numerics.spacing={dx}", f"water.spacing_ratio={ratio}"])
        else:
            cfg = load_case(f"{CASE}-3d", FLOE_ICE + ["setup.floe_width=0.12", "time.end_time=2.0",
                                                      f"numerics.spacing={dx}", f"water.spacing_ratio={ratio}"])
        res = completed_run(cfg, runs / f"{dim}d_dx{dx:g}_r{ratio}", device=device, plots=False)
        got = {c.name: c for c in check(res.out_dir, res.series, cfg)}
        heave = got["floe's largest mean heave [m]"]
        speed = got["largest speed, 2nd half [m/s]"]
        leaks = got["water particles through a wall or the floe [-]"]
        h = cfg.setup.floe_thickness
        hw = cfg.water.h_over_dx * dx * ratio
        tail = np.asarray(res.series["floe_heave"])[-max(1, len(res.series["floe_heave"]) // 10):]
        rows.append([f"{dim}D", f"{dx:g}", f"{dx * ratio:g}", f"{h / dx:.0f}", f"{2 * hw / h:.0f}",
                     f"{heave.measured * 1e3:.3f}", f"{heave.measured / (0.9 * h):.2%}",
                     "PASS" if heave.passed else "FAIL", f"{np.mean(tail) * 1e3:.3f}", f"{speed.measured:.3g}",
                     "PASS" if speed.passed else "FAIL",
                     f"{leaks.measured:.0f}", f"{res.summary['wall_seconds']:.0f}"])
    return write_table(
        results / "hydrostatic_tank_coarse_floe.md",
        "A floe 40 mm thick (elastic, 900 kg/m^3) laid at its draft with the stress of its weight on water at rest "
        "(the 2D quick tank, 0.4 m wide and 0.2 m deep, the floe 0.2 m wide, 3.2 s; the 3D tank, 0.24 m square "
        "and deep, the floe 0.12 m square, 2 s), each checked as the case is: the floe's largest mean heave "
        "against 2% of its draft, the water's largest speed over the run's second half against 1e-3 sqrt(g d), "
        "the water inside the floe or a wall; the mean heave over the run's last tenth (negative: below the draft). "
        "'2 h_w / H': how far the water's kernel reaches against the floe's thickness; above 1 it reaches past the "
        "floe's top, where the ghosts above the top face stand in for the ice that is not there (icesph.sph.fluid, "
        "the far face).",
        ["dim", "ice's dx [m]", "water's dx [m]", "H / dx", "2 h_w / H", "largest mean heave [mm]", "of the draft",
         "2%", "mean heave, last tenth [mm]", "largest speed, 2nd half [m/s]", "bound", "leaks", "wall [s]"],
        rows)


STUDIES = [
    Study("kernels", "the tank at rest with each pair kernel and smoothing length of the water",
          lambda p: p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                                   help="a case setting for every run"),
          lambda a: kernels(a.results, a.runs, a.device, a.set), "runs/hydrostatic-tank-kernels"),
    Study("coarse-floe", "a floe at its draft on water at the ice's spacing and at twice it, 2D and 3D",
          lambda p: None, lambda a: coarse_floe(a.results, a.runs, a.device), "runs/hydrostatic-tank-coarse-floe"),
]


def main(argv=None, case: str = CASE) -> int:
    return study_main(case, __doc__, STUDIES, argv)


if __name__ == "__main__":
    raise SystemExit(main())
