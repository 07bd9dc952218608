"""Studies of the flexural-gravity wave (``icesph study flexural-wave NAME``; :mod:`icesph.cases.studies`).

``resolution``: the shipped 1 m tank at two, four and eight particles through the sheet, and at four and eight
with the water twice as coarse as the ice, with a sound speed of 40 m/s, with a fifth of the water's viscosity, without
the density diffusion and with the ice's kernel (B-spline, h = 1.3 dx) for the water; a
sheet of 10 mm at two particles through it on the same water as the eighth (the water's share of the error
without the sheet's bending and mass); the 1 m tank at four and eight with three times the amplitude (3 mm);
the 0.5 m tank (bending restores as much as buoyancy there) at four and eight; the 1 m tank at four and
eight with the renormalised density diffusion (Antuono et al. 2010): the first mode's period
against the thin plate on water of finite depth, with the buoyancy model's period beside it
(``flexural_wave_resolution``).

``substeps``: the 1 m tank at four particles through the sheet on water at its spacing, and at eight on
water twice as coarse, with the ice taking 1 (one step for both), "auto" and 4 steps within each of the
water's (``water.ice_substeps``, :mod:`icesph.integration.multirate`): the period against the same plate on
water, with each run's wall time, the runs one after the other in one invocation
(``flexural_wave_substeps``).
"""

from __future__ import annotations

from pathlib import Path

from ...config import load_case
from ..studies import Study, completed_run, study_main, write_table
from .case import PERIOD_TOLERANCE, fit_mode, periods

CASE = "flexural-wave"

#: (tank length [m], the ice's spacing [m], the water's over it, end time [s], other settings): three periods of
#: each tank's mode
RUNS = ((1.0, 0.02, 1, 5.0, ()), (1.0, 0.01, 1, 5.0, ()), (1.0, 0.005, 1, 5.0, ()), (1.0, 0.01, 2, 5.0, ()), (1.0, 0.005, 2, 5.0, ()),
        (1.0, 0.01, 1, 5.0, ("water.sound_speed=40.0",)), (1.0, 0.01, 1, 5.0, ("water.viscosity_alpha=0.02",)),
        (1.0, 0.01, 1, 5.0, ("water.diffusion=0.0",)),
        (1.0, 0.01, 1, 5.0, ('water.kernel="cubic-spline"', "water.h_over_dx=1.3")),
        (1.0, 0.005, 1, 3.4, ("setup.thickness=0.01",)), (1.0, 0.01, 1, 5.0, ("setup.velocity_amplitude=0.012",)),
        (1.0, 0.005, 1, 5.0, ("setup.velocity_amplitude=0.012",)), (0.5, 0.01, 1, 2.2, ()), (0.5, 0.005, 1, 2.2, ()),
        (1.0, 0.01, 1, 5.0, ('water.diffusion_form="renormalised"',)),
        (1.0, 0.005, 1, 5.0, ('water.diffusion_form="renormalised"',)))


def resolution(results: Path, runs: Path, device: str = "cpu") -> Path:
    rows = []
    for length, dx, ratio, end, other in RUNS:
        cfg = load_case(CASE, [f"water.tank_x=[0.0, {length}]", f"numerics.spacing={dx}", f"time.end_time={end}"]
                        + ([f"water.spacing_ratio={ratio}"] if ratio != 1 else []) + list(other))
        tag = "".join(f"_{o.split('=')[0].split('.')[-1]}" for o in other)
        res = completed_run(cfg, runs / f"L{length:g}_dx{dx:g}_r{ratio}{tag}", device=device, plots=False)
        ref, fit = periods(cfg), fit_mode(res.series)
        err = fit["period"] / ref["water"] - 1.0
        rows.append([f"{length:g}", f"{ref['k'] * ref['depth']:.2f}", f"{cfg.setup.thickness / dx:.0f}", f"{ratio}",
                     ", ".join(other) or "-",
                     f"{fit['period']:.4f}", f"{ref['water']:.4f}", f"{err:+.2%}",
                     "PASS" if abs(err) <= PERIOD_TOLERANCE else "short", f"{ref['buoyancy']:.4f}",
                     f"{fit['residual']:.3f}", f"{int(max(res.series['water_leaks']))}",
                     f"{res.summary['wall_seconds']:.0f}"])
    return write_table(
        results / "flexural_wave_resolution.md",
        "The first standing mode of a tank covered by an ice sheet (E = 1 MPa, H = 40 mm, 0.164 m of water under "
        "it), the period fitted to the mode's amplitude (a damped oscillation about a slowly moving mean) against "
        "the thin plate on water of finite depth; the case's bar is 3%. In the 1 m tank the water's added mass is "
        "19 times the sheet's and bending restores 6% of what buoyancy does; in the 0.5 m tank 5.7 times and 93%.",
        ["L [m]", "kd", "H / dx", "water's dx / ice's", "other", "period [s]", "plate on water [s]", "error", "3%", "buoyancy model [s]",
         "fit misfit", "leaks", "wall [s]"],
        rows)


#: (the ice's spacing [m], the water's over it) of the substeps study
SUBSTEP_RUNS = ((0.01, 1), (0.005, 2))
SUBSTEPS = ("1", "auto", "4")


def substeps(results: Path, runs: Path, device: str = "cpu") -> Path:
    rows = []
    for dx, ratio in SUBSTEP_RUNS:
        for k in SUBSTEPS:
            value = f'"{k}"' if k == "auto" else k
            cfg = load_case(CASE, [f"numerics.spacing={dx}", f"water.spacing_ratio={ratio}", "time.end_time=5.0",
                                   f"water.ice_substeps={value}"])
            res = completed_run(cfg, runs / f"dx{dx:g}_r{ratio}_k{k}", device=device, plots=False)
            ref, fit = periods(cfg), fit_mode(res.series)
            err = fit["period"] / ref["water"] - 1.0
            rows.append([f"{cfg.setup.thickness / dx:.0f}", f"{ratio}", k, res.summary.get("ice_substeps", 1),
                         f"{res.summary['dt']:.4g}", f"{fit['period']:.5f}", f"{ref['water']:.4f}", f"{err:+.2%}",
                         "PASS" if abs(err) <= PERIOD_TOLERANCE else "short", f"{fit['residual']:.3f}",
                         f"{int(max(res.series['water_leaks']))}", f"{res.summary['wall_seconds']:.0f}"])
    return write_table(
        results / "flexural_wave_substeps.md",
        "The first standing mode of the 1 m tank covered by an ice sheet (as flexural_wave_resolution.md) with the "
        "ice taking k steps within each of the water's (water.ice_substeps; 1: one step for both, the shorter), "
        "the period against the thin plate on water of finite depth; the case's bar is 3%. Runs one after the "
        "other in this invocation, on this machine.",
        ["H / dx", "water's dx / ice's", "ice_substeps", "k", "dt [s]", "period [s]", "plate on water [s]", "error",
         "3%", "fit misfit", "leaks", "wall [s]"], rows)


STUDIES = [
    Study("substeps", "the period with the ice's steps inside the water's", lambda p: None,
          lambda a: substeps(a.results, a.runs, a.device), "runs/flexural-wave-substeps"),
    Study("resolution", "the period at two, four and eight particles through the sheet, in two tanks",
          lambda p: None, lambda a: resolution(a.results, a.runs, a.device), "runs/flexural-wave-resolution"),
]


def main(argv=None, case: str = CASE) -> int:
    return study_main(case, __doc__, STUDIES, argv)


if __name__ == "__main__":
    raise SystemExit(main())
