"""Studies of the added-mass cases (``icesph study added-mass-plate NAME``, ``icesph study added-mass NAME``;
:mod:`icesph.cases.studies`).

``resolution [--spacings 0.005,0.0025] [--set KEY=VALUE]``: the added mass of the CASE against the impulsive
potential flow's at each particle spacing (the water's kernel reaches 2 h_w = 4 dx beyond a body's faces, so
the body the water sees is larger by a fraction of dx / a) (``<case>_resolution``).

``substeps [--spacings 0.005] [--substeps 1,auto,4]``: the floe's added mass with the ice taking several steps
within each of the water's (``water.ice_substeps``, :mod:`icesph.integration.multirate`), against the same
potential flow, with each run's wall time, the runs one after the other in one invocation
(``<case>_substeps``).
"""

from __future__ import annotations

from pathlib import Path

from ...config import load_case
from ..studies import Study, completed_run, study_main, write_table
from .case import _layout, measured, reference_added_mass

CASE = "added-mass"


def resolution(case: str, spacings, results: Path, runs: Path, device: str = "cpu", extra=()) -> Path:
    rows = []
    for dx in spacings:
        cfg = load_case(case, [f"numerics.spacing={dx!r}", *extra])
        res = completed_run(cfg, runs / case / f"dx{dx:g}", device=device)
        summary = res.summary
        ref, err = reference_added_mass(cfg)
        got = measured(res.series, cfg)
        a = _layout(cfg)[0]
        rows.append([f"{dx:g}", f"{a / dx:.0f}", summary["particles"], f"{got['added_mass']:.4g}", f"{ref:.4g}",
                     f"{got['added_mass'] / ref - 1:+.4f}", f"{summary['wall_seconds']:.0f}"])
    return write_table(
        results / f"{case.replace('-', '_')}_resolution.md",
        f"Added mass of the case {case} (2D) at each spacing of its particles (the body's, the walls' and the "
        "water's), against the impulsive potential flow for the tank and body as laid out "
        "(cases/added_mass/potential.py).",
        ["dx [m]", "a / dx", "particles", "m_a [kg/m]", "potential flow [kg/m]", "relative error", "wall [s]"], rows)


def substeps(case: str, spacings, values, results: Path, runs: Path, device: str = "cpu") -> Path:
    rows = []
    for dx in spacings:
        for k in values:
            value = f'"{k}"' if k == "auto" else k
            cfg = load_case(case, [f"numerics.spacing={dx!r}", f"water.ice_substeps={value}"])
            res = completed_run(cfg, runs / case / f"dx{dx:g}_k{k}", device=device, plots=False)
            summary = res.summary
            ref, _ = reference_added_mass(cfg)
            got = measured(res.series, cfg)
            rows.append([f"{dx:g}", k, summary.get("ice_substeps", 1), f"{summary['dt']:.4g}", summary["particles"],
                         f"{got['added_mass']:.4g}", f"{ref:.4g}", f"{got['added_mass'] / ref - 1:+.4f}",
                         f"{summary['wall_seconds']:.0f}"])
    return write_table(
        results / f"{case.replace('-', '_')}_substeps.md",
        f"Added mass of the case {case} (2D) with the ice taking k steps within each of the water's "
        "(water.ice_substeps; 1: one step for both, the ice's), against the impulsive potential flow "
        "(cases/added_mass/potential.py); the case's bar is 5%. The water's force on the floe is held over "
        "the ice's steps between the water's. Runs one after the other in this invocation, on this machine.",
        ["dx [m]", "ice_substeps", "k", "dt [s]", "particles", "m_a [kg/m]", "potential flow [kg/m]",
         "relative error", "wall [s]"], rows)


def _resolution_args(p):
    p.add_argument("--spacings", default="0.005,0.0025", help="comma-separated spacings [m]")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="a case setting for every run")


STUDIES = [
    Study("resolution", "the added mass at several spacings against potential flow", _resolution_args,
          lambda a: resolution(a.case, [float(v) for v in a.spacings.split(",")], a.results, a.runs, a.device, a.set),
          "runs/added-mass-resolution"),
    Study("substeps", "the added mass with the ice's steps inside the water's",
          lambda p: (p.add_argument("--spacings", default="0.005", help="comma-separated spacings [m]"),
                     p.add_argument("--substeps", default="1,auto,4", help="comma-separated water.ice_substeps")),
          lambda a: substeps(a.case, [float(v) for v in a.spacings.split(",")], a.substeps.split(","), a.results,
                             a.runs, a.device),
          "runs/added-mass-substeps"),
]


def main(argv=None, case: str = CASE) -> int:
    return study_main(case, __doc__, STUDIES, argv)


if __name__ == "__main__":
    raise SystemExit(main())
