"""Studies of the floating beam (``icesph study floating-beam NAME``; :mod:`icesph.cases.studies`).

``convergence [--spacings 0.0066667 0.005 0.0033333]``: the deflection under the line load at 0, l_c and 2 l_c
at each spacing against the Winkler closed forms, Hetenyi's thin beam and the Timoshenko beam
(``winkler_convergence``).

``load``: the beam at a small and at a large load, the large one also with a thick freeboard (a light ice: the
top stays dry without the dry-top model), with the Gray artificial stress and with the hourglass control:
which part of the water model or of the solver makes the response depart from the linear closed form
(``winkler_load``).

``water`` (of ``floating-beam-water``): the sheet on water as particles against the same sheet on the buoyancy
model at the same spacing, at the quick spacing under three loads (1, 2 and 3 mm under the load) and on twice
the depth, and at the shipped spacing (``floating_beam_water``).

``interface`` (of ``floating-beam-water``): where the water's shortfall comes from. The sheet at four particles
through it, loaded and not, settled for 8 s: the water's force on the sheet's particles (from their water
impulse over the last second), column by column, against the sinking under the load, and the change of the
pressure on the tank's bottom, at the run's end and 4 s before (``floating_beam_water_interface``).
"""

from __future__ import annotations

from pathlib import Path

from ...config import load_case
from ..studies import Study, completed_run, study_main, write_table
from . import case as fb

CASE = "floating-beam"


def _point(res, cfg, k):
    """(Timoshenko row, Hetenyi row) of the floating beam's check at point k (0: centre, 1: l_c, 2: 2 l_c)."""
    checks = fb.check(res.out_dir, res.series, cfg)
    return checks[2 * k], checks[2 * k + 1]


def convergence(spacings, results: Path, runs: Path, device: str = "cpu") -> Path:
    """The floating beam under a line load at several spacings: deflection at 0, l_c, 2 l_c against the
    Winkler closed form."""
    rows = []
    for dx in spacings:
        cfg = load_case(CASE, [f"numerics.spacing={dx}", "time.snapshot_interval=0.8"])
        res = completed_run(cfg, runs / f"dx{dx:g}", device=device)
        row = [dx, round(cfg.setup.thickness / dx), res.summary["particles"]]
        for k in range(3):
            timo, thin = _point(res, cfg, k)
            row += [thin.measured, (thin.measured - thin.reference) / thin.reference,
                    (timo.measured - timo.reference) / timo.reference]
        rows.append(row + [res.summary["wall_seconds"]])
    p = fb.winkler_parameters(cfg)
    return write_table(
        results / "winkler_convergence.md",
        f"Floating beam (case floating-beam) under a {cfg.setup.line_load:g} N/m line load, settled over "
        f"{cfg.time.end_time:g} s, against the infinite beam on a Winkler foundation k = rho_w g: Hetenyi's thin "
        f"beam (w(0) = {float(fb.reference_deflection(cfg, 0.0)) * 1e3:.4g} mm, l_c = "
        f"{p['characteristic_length']:.4g} m) and the Timoshenko beam (shear deformation included: w(0) = "
        f"{float(fb.timoshenko_deflection(cfg, 0.0)) * 1e3:.4g} mm). Errors relative to each point's own "
        "reference deflection.",
        ["dx [m]", "particles through h", "particles", "w(0) [m]", "error at 0, Hetenyi", "error at 0, Timoshenko",
         "w(l_c) [m]", "error at l_c, Hetenyi", "error at l_c, Timoshenko", "w(2 l_c) [m]",
         "error at 2 l_c, Hetenyi", "error at 2 l_c, Timoshenko", "wall [s]"], rows, csv=True)


#: (line load [N/m], ice density [kg/m^3], linear drag [1/s], artificial stress epsilon, hourglass zeta)
LOAD_VARIANTS = [(4.34, 900.0, 33.0, 0.0, 0.0), (52.0, 900.0, 33.0, 0.0, 0.0), (52.0, 500.0, 44.0, 0.0, 0.0),
                 (52.0, 900.0, 33.0, 0.3, 0.0), (4.34, 900.0, 33.0, 0.0, 2.0), (52.0, 900.0, 33.0, 0.0, 2.0)]


def load(results: Path, runs: Path, device: str = "cpu") -> Path:
    """The floating beam at a small and at a large load, the large one also with a thick freeboard (a light
    ice: the top stays dry without the dry-top model) and with the Gray artificial stress: which part of
    the water model or of the solver makes the response depart from the linear closed form."""
    rows = []
    for load_, rho, drag, eps, zeta in LOAD_VARIANTS:
        cfg = load_case(CASE, [f"setup.line_load={load_}", f"material.density={rho}", f"water.drag_linear={drag}",
                               f"numerics.artificial_stress_epsilon={eps}", f"numerics.hourglass={zeta}",
                               "time.snapshot_interval=0.8"])
        res = completed_run(cfg, runs / f"F{load_:g}_rho{rho:g}_eps{eps:g}_zeta{zeta:g}", device=device)
        freeboard = cfg.setup.thickness * (1.0 - rho / cfg.water.density)
        (t0, h0), (t2, h2) = _point(res, cfg, 0), _point(res, cfg, 2)
        rows.append([load_, rho, freeboard, eps, zeta, t0.measured, h0.reference, t0.reference,
                     t0.measured / freeboard, (h0.measured - h0.reference) / h0.reference,
                     (t0.measured - t0.reference) / t0.reference, (h2.measured - h2.reference) / h2.reference,
                     (t2.measured - t2.reference) / t2.reference])
    return write_table(
        results / "winkler_load.md",
        f"Floating beam (case floating-beam, {round(cfg.setup.thickness / cfg.numerics.spacing)} particles through "
        f"h, {cfg.time.end_time:g} s) at two loads; errors relative to each point's own reference deflection "
        "(Hetenyi's thin beam, or the Timoshenko beam with shear). The large load pushes "
        "the top under water (three times the freeboard) with rho_i = 900, not with rho_i = 500. The last two "
        "rows have the hourglass control on (numerics.hourglass = 2, as the elastic validation cases).",
        ["line load [N/m]", "ice density [kg/m^3]", "freeboard [m]", "artificial stress eps", "hourglass zeta",
         "w(0) [m]", "Hetenyi w(0) [m]", "Timoshenko w(0) [m]", "w(0) / freeboard", "error at 0, Hetenyi",
         "error at 0, Timoshenko", "error at 2 l_c, Hetenyi", "error at 2 l_c, Timoshenko"], rows, csv=True)


#: (spacing [m], line load [N/m], water depth [m], the water's spacing over the ice's) of the water study: the
#: static deflection does not depend on the depth, the water's pressure under the sheet does (on 0.1 m the
#: water does not settle in the 3 s: its long waves are slower, and the centre still moves by more than its
#: deflection); the eighth with the water at the quarter's spacing tells the water's resolution from the ice's
WATER_VARIANTS = [(0.01, 4.34, 0.2, 1), (0.01, 8.68, 0.2, 1), (0.01, 13.02, 0.2, 1), (0.005, 4.34, 0.2, 1),
                  (0.01, 4.34, 0.4, 1), (0.005, 4.34, 0.2, 2)]


def water(results: Path, runs: Path, device: str = "cpu") -> Path:
    """The floating beam on water as particles (``floating-beam-water``) against the buoyancy model at the same
    spacing, at each of :data:`WATER_VARIANTS`: the deflection at 0, l_c and 2 l_c of each model and the
    water's departure from the buoyancy model's."""
    rows = []
    for dx, load_, depth, ratio in WATER_VARIANTS:
        # deeper: the same sound speed, 10 times the flow speed the shipped depth allows (the sheet at rest
        # moves the water far slower than either)
        deeper = ["water.max_flow_speed=1.98"] if depth > 0.2 else []
        coarse = [f"water.spacing_ratio={ratio}"] if ratio != 1 else []
        cfg = load_case("floating-beam-water", [f"numerics.spacing={dx}", f"setup.line_load={load_}",
                                                f"water.depth={depth}"] + deeper + coarse)
        tag = ("" if depth == 0.2 else f"_d{depth:g}") + ("" if ratio == 1 else f"_r{ratio}")
        res = completed_run(cfg, runs / f"dx{dx:g}_P{load_:g}{tag}", device=device)
        checks = {c.name.strip(): c for c in fb.check(res.out_dir, res.series, cfg)}
        row = [dx, round(cfg.setup.thickness / dx), ratio, load_, depth]
        for k in range(3):
            c = checks[f"buoyancy model, this spacing, at {k} l_c [m]"]
            row += [c.measured, c.reference, c.measured / c.reference - 1.0]
        row += [checks["centre's motion over the last 10% [-]"].measured, int(max(res.series["water_leaks"])),
                res.summary["particles"], res.summary["wall_seconds"]]
        rows.append(row)
    return write_table(
        results / "floating_beam_water.md",
        "Floating beam on water as particles (case floating-beam-water, a "
        f"{cfg.water.tank_x[1] - cfg.water.tank_x[0]:g} m tank, open water beyond the sheet's ends, settled over "
        f"{cfg.time.end_time:g} s with the load from {cfg.setup.load_start:g} s) against the same sheet on the "
        "buoyancy model at the same spacing (case floating-beam). The water's deflection is the sheet's sinking "
        "since the load came on plus the rise of the whole water level, P / (rho_w g W). The issue's bar: within "
        "2% at each point. 'centre's motion': over the last 10% of the run, a fraction of its deflection.",
        ["dx [m]", "particles through h", "water's dx / ice's", "line load [N/m]", "water depth [m]", "w(0), water [m]", "w(0), buoyancy [m]", "at 0",
         "w(l_c), water [m]", "w(l_c), buoyancy [m]", "at l_c", "w(2 l_c), water [m]", "w(2 l_c), buoyancy [m]",
         "at 2 l_c", "centre's motion", "leaks", "particles", "wall [s]"], rows)


#: the interface study's runs: the quick spacing, settled for 8 s
INTERFACE = ["numerics.spacing=0.01", "time.end_time=8.0", "water.settling_time=8.0", "time.snapshot_interval=1.0"]


def _columns(run_dir, dx):
    """Per column of the sheet (x at t = 0): its bottom row's height at the run's end [m] and the water's mean
    vertical force on the column over the last second [N/m] (from the snapshots' water impulse, counted from
    t = 0); with the water's positions and pressures at the end and 4 s before."""
    import h5py
    import numpy as np

    from ...builder import lattice_columns

    snaps = sorted((Path(run_dir) / "snapshots").glob("snap_*.h5"))
    times = []
    for path in snaps:
        with h5py.File(path, "r") as f:
            times.append(float(f.attrs["time"]))
    def before(seconds):
        return snaps[int(np.argmin(np.abs(np.array(times) - (times[-1] - seconds))))]

    earlier = before(4.0)
    with h5py.File(before(1.0), "r") as a, h5py.File(snaps[-1], "r") as b:
        ice = b["body"][...] < 0
        force = (b["water_impulse"][...] - a["water_impulse"][...])[ice] / (b.attrs["time"] - a.attrs["time"])
        x0 = (b["position"][...] - b["displacement"][...])[ice]
        y = b["position"][...][ice, 1]
        water = [(b["water/position"][...], b["water/pressure"][...])]
    with h5py.File(earlier, "r") as e:
        water.append((e["water/position"][...], e["water/pressure"][...]))
    which, xc = lattice_columns(x0, dx)
    bottom = x0[:, 1] < x0[:, 1].min() + 0.5 * dx
    height = np.bincount(which[bottom], weights=y[bottom]) / np.bincount(which[bottom])
    return xc, height, np.bincount(which, weights=force[:, 1]), water


def interface(results: Path, runs: Path, device: str = "cpu") -> Path:
    """The loaded and the unloaded sheet on water as particles, settled for 8 s at four particles through it:
    column by column, the sinking under the load, the change of the water's force on the column over rho_w g
    dx (Winkler: the sinking plus the rise of the whole level, the same everywhere) and of the pressure on the
    tank's bottom (a fluid at rest: the same everywhere)."""
    import numpy as np

    from ...water.buoyancy import up_axis

    done = {}
    for name, load_ in (("loaded", None), ("unloaded", 0.0)):
        cfg = load_case("floating-beam-water", INTERFACE + ([] if load_ is None else [f"setup.line_load={load_}"]))
        done[name] = (cfg, completed_run(cfg, runs / name, device=device, plots=False))
    cfg = done["loaded"][0]
    dx, w = cfg.numerics.spacing, cfg.water
    rho_g = w.density * up_axis(cfg.physics.gravity)[1]
    xc, yl, fl, wl = _columns(done["loaded"][1].out_dir, dx)
    _, yu, fu, wu = _columns(done["unloaded"][1].out_dir, dx)
    sinking = yu - yl
    force = (fl - fu) / (rho_g * dx)

    def bottom_dp(k, xv):
        (_, pa), (xb, pb) = wl[k], wu[k]
        near = (xb[:, 1] < xb[:, 1].min() + 2.5 * dx) & (np.abs(xb[:, 0] - xv) < 0.05)
        return float(np.mean(pa[near] - pb[near]))

    rows = []
    for xv in (0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9):
        k = int(np.argmin(np.abs(xc - xv)))
        rows.append([f"{xc[k]:.3f}", f"{sinking[k] * 1e3:.4f}", f"{force[k] * 1e3:.4f}",
                     f"{(force[k] - sinking[k]) * 1e3:.4f}", f"{bottom_dp(0, xv):.3f}", f"{bottom_dp(1, xv):.3f}"])
    rise = fb.level_rise(cfg)
    t_end = cfg.time.end_time
    return write_table(
        results / "floating_beam_water_interface.md",
        f"The floating beam on water as particles at four particles through the sheet (dx = {dx:g} m), with the "
        f"load ({cfg.setup.line_load:g} N/m) and without it, the water settling at {w.settling_rate:g}/s for "
        f"{t_end:g} s, and the difference of the two at its end. 'water's force': the change of the water's "
        "vertical force on the sheet's column (its mean over the last second) over rho_w g dx, which on the "
        "Winkler foundation (and on water at rest) is the sinking plus the rise of the whole level, the same at "
        "every x: the last but two column. The bottom's pressure, which on water at rest rises by the same "
        "P / W everywhere, is the mean over the bottom's three rows within 0.05 m of x.",
        ["x [m]", "sinking [mm]", "water's force / (rho_w g dx) [mm]", "force less sinking [mm]",
         f"bottom's pressure change at {t_end:g} s [Pa]", f"at {t_end - 4.0:g} s [Pa]"],
        rows,
        tail=["", f"The rise of the whole level, P / (rho_w g W): {rise * 1e3:.4f} mm; the bottom's uniform rise on "
                  f"water at rest, P / W: {cfg.setup.line_load / (w.tank_x[1] - w.tank_x[0]):.3f} Pa. Total "
                  f"change of the water's force on the sheet: {float(np.sum(fl - fu)):.4f} N/m "
                  f"(the load: {cfg.setup.line_load:g} N/m)."])


STUDIES = [
    Study("convergence", "the deflection at several spacings against the Winkler closed forms",
          lambda p: p.add_argument("--spacings", nargs="+", type=float, default=[0.0066667, 0.005, 0.0033333]),
          lambda a: convergence(a.spacings, a.results, a.runs, a.device), "runs/winkler-convergence"),
    Study("load", "the beam at two loads, with a thick freeboard, artificial stress and the hourglass control",
          lambda p: None, lambda a: load(a.results, a.runs, a.device), "runs/winkler-load"),
    Study("water", "floating-beam-water: the sheet on water as particles against the buoyancy model",
          lambda p: None, lambda a: water(a.results, a.runs, a.device), "runs/floating-beam-water-study"),
    Study("interface", "floating-beam-water: the water's force on the sheet and the bottom's pressure at rest",
          lambda p: None, lambda a: interface(a.results, a.runs, a.device), "runs/floating-beam-water-interface"),
]


def main(argv=None, case: str = CASE) -> int:
    return study_main(case, __doc__, STUDIES, argv)


if __name__ == "__main__":
    raise SystemExit(main())
