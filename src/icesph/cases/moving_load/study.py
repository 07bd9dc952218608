"""Studies of the moving load (``icesph study moving-load NAME``; :mod:`icesph.cases.studies`).

``speeds``: the shipped case (four particles through the sheet, water as particles) with the load at a
quarter, a half and 0.6 of the minimum phase speed, and at half of it on the buoyancy model
(``moving-load-buoyancy``: the same sheet and spacing) and with eight particles through the sheet on the
water at the four's spacing; the deflection at speed under the load less its
shoulders', and its ratio to the same run's at rest, against the closed forms with and without the water's
inertia (``moving_load_speeds``). The slower loads cover less of the sheet; the fastest runs 0.6 s less, to
stop 5 l_c from the sheet's end.
"""

from __future__ import annotations

from pathlib import Path

from ...config import load_case
from ..studies import Study, completed_run, study_main, write_table
from .case import DEFLECTION_TOLERANCE, deflections, parameters, references

CASE = "moving-load"

#: (U / c_min, water model, other settings): the faster load runs for less time, so that it stops 5 l_c from the
#: sheet's end
RUNS = ((0.25, "particles", ()), (0.5, "particles", ()), (0.6, "particles", ("time.end_time=5.4",)),
        (0.5, "buoyancy", ()), (0.5, "particles", ("numerics.spacing=0.005", "water.spacing_ratio=2")))


def _case(fraction: float, model: str, other=()):
    speed = round(fraction * parameters(load_case(CASE))["c_min"], 3)
    return load_case(CASE if model == "particles" else f"{CASE}-buoyancy", [f"setup.load_speed={speed}"] + list(other))


def speeds(results: Path, runs: Path, device: str = "cpu") -> Path:
    rows = []
    for fraction, model, other in RUNS:
        cfg = _case(fraction, model, other)
        tag = "".join(f"_{o.split('=')[0].split('.')[-1]}" for o in other)
        res = completed_run(cfg, runs / f"U{fraction:g}_{model}{tag}", device=device, plots=False)
        ref, both = references(cfg), deflections(res.series, cfg)
        got = both["speed"]
        own = ref["water"] if model == "particles" else ref["buoyancy"]
        err = got["mean"] / own - 1.0
        ratio_err = both["amplification"] / (own / ref["static"]) - 1.0
        leaks = f"{int(max(res.series['water_leaks']))}" if model == "particles" else "-"
        rows.append([f"{fraction:g}", f"{cfg.setup.load_speed:g}", model, ", ".join(other) or "-",
                     f"{got['mean'] * 1e3:.4f}", f"{ref['water'] * 1e3:.4f}", f"{ref['buoyancy'] * 1e3:.4f}",
                     f"{ref['static'] * 1e3:.4f}", f"{err:+.2%}",
                     "PASS" if abs(err) <= DEFLECTION_TOLERANCE else "short",
                     f"{both['rest']['mean'] * 1e3:.4f}", f"{both['amplification']:.3f}",
                     f"{own / ref['static']:.3f}", f"{ratio_err:+.2%}",
                     "PASS" if abs(ratio_err) <= DEFLECTION_TOLERANCE else "short",
                     f"{got['motion']:.3f}", leaks, f"{res.summary['wall_seconds']:.0f}"])
    return write_table(
        results / "moving_load_speeds.md",
        "A line load (P = 4.34 N/m over 20 mm) moving over floating ice (E = 1 MPa, h = 40 mm, l_c = 0.156 m, 0.164 m "
        "of water under it, c_min = 1.219 m/s), four particles through the sheet unless 'other' says: the deflection under the load "
        "less the mean of its deflections 4 l_c ahead and behind, averaged over the run's last 0.5 s, against the "
        "closed forms (the thin plate on water of finite depth with the water's inertia; without it, the buoyancy "
        "model's), each run against its own water model's; the case's bar is 5%. 'over rest': the deflection at "
        "speed over the same run's at rest (the load stands until it has settled, then accelerates), against the "
        "closed forms' ratio: the speed's effect, whatever the sheet's stiffness at this spacing.",
        ["U / c_min", "U [m/s]", "water", "other", "deflection [mm]", "plate on water [mm]", "buoyancy model [mm]",
         "at rest, closed form [mm]", "error", "5%", "at rest, same run [mm]", "over rest", "over rest, closed form",
         "error", "5%", "motion at speed", "leaks", "wall [s]"],
        rows)


STUDIES = [
    Study("speeds", "the steady deflection at three speeds, water as particles, and at one on the buoyancy model",
          lambda p: None, lambda a: speeds(a.results, a.runs, a.device), "runs/moving-load-speeds"),
]


def main(argv=None, case: str = CASE) -> int:
    return study_main(case, __doc__, STUDIES, argv)


if __name__ == "__main__":
    raise SystemExit(main())
