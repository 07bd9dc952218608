"""Studies of level ice against the sloping structure (``icesph study sloping-structure NAME``;
:mod:`icesph.cases.studies`).

``breaking [--cases sloping-structure sloping-structure-31mpa] [--set KEY=VALUE --tag T]``: the shipped cases
at full length: breaking events, lengths, loads per cycle, Croasdale's breaking term (``sloping_structure<T>``
and ``sloping_structure_events<T>``). Each run is kept in ``<runs>/<case><T>`` (the folder ``icesph check
CASE`` keeps its run in, by default), with its snapshots and plots.

``first-break [--spacings 0.01] [--angles 30 45 60] [--frictions 0] [--drags 0] [--fracture-energy G]
[--hourglass Z] [--end-time 1.6] [--set KEY=VALUE] [--tag T]``: the first break of the case (by default the
61 MPa set) against resolution, slope angle, the face's friction and the water's drag: breaking length, the
crack's distance from the face, its time and the peak load before it (``sloping_first_break[_gf<G>][_hourglass<Z>]<T>``).

``water [--depths 0.6] [--end-time 1.6] [--set KEY=VALUE]``: the first break with the water as particles
(``sloping-structure-water`` at each depth) beside buoyancy alone (``sloping-structure``): the break, the
loads before it and the water's share of them (``sloping_structure_water``).

``theory [--cases sloping-structure sloping-structure-31mpa]``: where beam theory puts the first break,
quasi-static, with the water's added mass and with a flooded top (:mod:`icesph.cases.sloping_structure.theory`;
seconds, no run) (``sloping_theory``).
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path

from ...config import load_case
from ...config.loader import apply_overrides, parse_case, read_case_table
from ...errors import CaseError
from ...materials import material_from_config
from ..studies import Study, completed_run, study_main, write_table
from . import case as ss

CASE = "sloping-structure"
#: the shipped parameter sets
SETS = ["sloping-structure", "sloping-structure-31mpa"]


def _values(cases, overrides, key) -> str:
    """The distinct values of ``key(cfg)`` over the cases with ``overrides``, for a table's note."""
    vals = sorted({key(load_case(name, list(overrides))) for name in cases})
    return ", ".join(f"{v:g}" for v in vals)


def breaking(cases, results: Path, runs: Path, device: str = "cpu", overrides=(), tag: str = "") -> list[Path]:
    """The sloping-structure cases at full length: breaking events, lengths, loads per cycle, Croasdale's
    breaking term. Each run is kept in ``runs/<case><tag>`` (snapshots, plots) and summarised in a table
    (``sloping_structure<tag>``); ``overrides``: ``KEY=VALUE`` settings applied to every case (give them a
    ``tag``)."""
    if overrides and not tag:
        raise CaseError("sloping-structure breaking: --set needs a --tag, so that the shipped cases' runs and "
                        "table stay")
    rows, events_rows = [], []
    for name in cases:
        cfg = load_case(name, list(overrides))
        res = completed_run(cfg, runs / (name + tag), device=device)
        events = ss.breaking_events(res.series, cfg)
        cycles = ss.cycle_loads(res.series, events)
        lc = ss.characteristic(cfg)
        hb = ss.croasdale_breaking_load(cfg)
        mat = material_from_config(cfg.material)
        first = events[0]["length"] if events else float("nan")
        dist = events[0]["distance"] if events else float("nan")
        mean = sum(c["mean"] for c in cycles) / len(cycles) if cycles else float("nan")
        rows.append([name, cfg.material.youngs_modulus, mat.plane_strain_tensile_strength(), mat.cohesion, lc,
                     first, dist, cfg.setup.reference_breaking_length or float("nan"), first / lc, len(events),
                     res.series["pieces"][-1], mean, cycles[0]["peak"] if cycles else float("nan"), hb,
                     mean / hb, res.summary["wall_seconds"]])
        for k, e in enumerate(events):
            c = cycles[k] if k < len(cycles) else {"mean": float("nan"), "peak": float("nan")}
            events_rows.append([name, k + 1, e["time"], e["length"], e["distance"], e["length"] / lc, c["mean"],
                                c["peak"]])
    table = write_table(
        results / f"sloping_structure{tag}.md",
        "Level ice against a downward sloping structure (paper Sec. 5.3), shipped cases"
        + (" with the settings below" if overrides else " as they are")
        + f" (slope {_values(cases, overrides, lambda c: c.setup.slope_angle_deg)} deg, "
        f"dx = H/{_values(cases, overrides, lambda c: round(c.setup.thickness / c.numerics.spacing))}, "
        f"V = {_values(cases, overrides, lambda c: c.setup.speed)} m/s, face friction mu = "
        f"{_values(cases, overrides, lambda c: c.setup.friction_coefficient)}). "
        "Croasdale's 2D breaking term with the same mu. The first crack's distance from the face is measured "
        "where the face crosses the water level, at the time of the break."
        + (f" Set: {', '.join(overrides)}." if overrides else "") + " Runs kept in " + str(runs) + ".",
        ["case", "E [Pa]", "tensile strength (driver) [Pa]", "cohesion [Pa]", "l_c [m]", "first breaking length [m]",
         "first crack from the face [m]", "model test [m]", "first / l_c", "breaking events", "pieces at the end",
         "mean cycle load H [N/m]", "first-cycle peak H [N/m]", "Croasdale H_B [N/m]", "mean / H_B", "wall [s]"],
        rows, csv=True)
    events = write_table(
        results / f"sloping_structure_events{tag}.md",
        "Every breaking event of the runs above, with the load of the cycle that ends in it.",
        ["case", "event", "time [s]", "broken piece length [m]", "crack from the face [m]", "length / l_c",
         "mean H of the cycle before [N/m]", "peak H of the cycle before [N/m]"], events_rows, csv=True)
    return [table, events]


def first_break(spacings, angles, results: Path, runs: Path, device: str = "cpu", case: str = CASE,
                fracture_energy: float | None = None, hourglass: float | None = None, frictions=(0.0,),
                tag: str = "", end_time: float = 1.6, overrides=(), drags=(0.0,)) -> Path:
    """The first break of the sloping-structure case (by default E = 61 MPa) against resolution, slope angle
    and the face's friction: breaking length, the crack's distance from the face, time, and the peak load
    before it; with ``fracture_energy``, the softening from it; with ``hourglass``, the hourglass control at
    that zeta; ``drags``: the water's quadratic drag lambda_2 [1/m]; ``overrides``: more ``KEY=VALUE``
    settings. ``tag`` is appended to the file name; each run goes to ``end_time`` [s]."""
    rows = []
    cfg = None
    for dx, angle, mu, drag in itertools.product(spacings, angles, frictions, drags):
        settings = list(overrides) + [f"numerics.spacing={dx}", f"setup.slope_angle_deg={angle}",
                                      f"setup.friction_coefficient={mu}", f"water.drag_quadratic={drag}",
                                      f"time.end_time={end_time}", f"time.snapshot_interval={end_time}"]
        settings += [] if hourglass is None else [f"numerics.hourglass={hourglass}"]
        table = apply_overrides(read_case_table(case)[0], settings)
        if fracture_energy is not None:
            table["material"].pop("softening_strain", None)
            table["material"]["fracture_energy"] = fracture_energy
        cfg = parse_case(table)
        label = f"dx{dx:g}_slope{angle:g}_mu{mu:g}_drag{drag:g}_t{end_time:g}"
        label += ("" if fracture_energy is None else f"_gf{fracture_energy:g}") + \
            ("" if hourglass is None else f"_hourglass{hourglass:g}") + tag
        res = completed_run(cfg, runs / case / label, device=device)
        events = ss.breaking_events(res.series, cfg)
        lc = ss.characteristic(cfg)
        nan = float("nan")
        first = events[0] if events else {"time": nan, "length": nan, "distance": nan}
        cycles = ss.cycle_loads(res.series, events[:1])
        peak = cycles[0]["peak"] if cycles else float("nan")
        rows.append([dx, round(cfg.setup.thickness / dx), angle, mu, drag, first["time"], first["length"],
                     first["distance"], first["length"] / lc, peak, ss.croasdale_breaking_load(cfg),
                     res.summary["wall_seconds"]])
    return write_table(
        results / ("sloping_first_break" + (f"_gf{fracture_energy:g}" if fracture_energy is not None else "")
                   + (f"_hourglass{hourglass:g}" if hourglass is not None else "") + tag + ".md"),
        "First break of level ice against the downward sloping structure (E = "
        f"{cfg.material.youngs_modulus / 1e6:g} MPa, sigma_b = "
        f"{material_from_config(cfg.material).plane_strain_tensile_strength() / 1e3:.4g} kPa, "
        f"H = {cfg.setup.thickness:g} m, V = {cfg.setup.speed:g} m/s), run to {end_time:g} s. Model test: 0.253 m; "
        f"the paper's SPH: 0.297 m; l_c = {ss.characteristic(cfg):.4g} m."
        + (f" Softening from a fracture energy of {fracture_energy:g} J/m^2." if fracture_energy is not None else "")
        + (f" Hourglass control zeta = {hourglass:g}." if hourglass is not None else "")
        + (f" Set: {', '.join(overrides)}." if overrides else ""),
        ["dx [m]", "particles through H", "slope angle [deg]", "face friction mu", "drag lambda_2 [1/m]",
         "first break time [s]", "breaking length [m]", "crack from the face [m]", "length / l_c",
         "peak H before it [N/m]", "Croasdale H_B [N/m]", "wall [s]"], rows, csv=True)


#: the water variant of the 61 MPa set (water as particles)
WATER_CASE = "sloping-structure-water"


def leaks_at_end(cfg, run_dir: Path) -> float:
    """The water particles inside the ice, a body or a wall in the run's last snapshot, by the leak count of
    this version (:meth:`icesph.diagnostics.Diagnostics.water_leaks`, with the model built again from the
    case); nan without water particles or snapshots."""
    import h5py
    import numpy as np

    from ...run import Simulation

    snaps = sorted((Path(run_dir) / "snapshots").glob("snap_*.h5"))
    if cfg.water is None or cfg.water.model != "particles" or not snaps:
        return float("nan")
    with h5py.File(snaps[-1], "r") as h:
        x = np.concatenate([h["position"][:], h["water/position"][:]])
    return float(Simulation(cfg, "cpu").diagnostics.water_leaks(x))


def water(depths, results: Path, runs: Path, device: str = "cpu", end_time: float = 1.6, overrides=()) -> Path:
    """The first break with the water as particles (``sloping-structure-water`` at each of ``depths`` [m],
    with the case's sound speed, or 10.5 sqrt(2 g d) where a deeper tank needs more than the case's for its
    check on c_0)
    beside the same ice, structure and speed on buoyancy alone (``sloping-structure``), each run to
    ``end_time`` [s]: the first break's time, length and the crack's distance from the face, the peak and
    mean horizontal load before it (the mean from the first contact, where H first exceeds a hundredth of
    its peak), the water's own share of that mean on the structure (``structure_water_fx``), Croasdale's
    breaking term, the model test's length, the most water particles inside the ice or a wall at any output
    as the run counted them and in its last snapshot as this version counts them (a leak is a failure), and
    each run's particles and wall time."""
    import numpy as np

    rows, cfg = [], None
    variants = [(CASE, None)] + [(WATER_CASE, d) for d in depths]
    for case, depth in variants:
        settings = list(overrides) + [f"time.end_time={end_time}", f"time.snapshot_interval={end_time}"]
        if depth is not None:
            # the case's sound speed where it meets the bound 10 sqrt(2 g d), else 10.5 sqrt(2 g d) rounded up
            c0 = read_case_table(case)[0]["water"]["sound_speed"]
            if c0 < 10.0 * math.sqrt(2.0 * 9.81 * depth):
                c0 = math.ceil(10.5 * math.sqrt(2.0 * 9.81 * depth))
            settings += [f"water.depth={depth}", f"water.sound_speed={c0:g}"]
        cfg = load_case(case, settings)
        label = f"t{end_time:g}" + ("" if depth is None else f"_depth{depth:g}")
        res = completed_run(cfg, runs / case / label, device=device)
        events = ss.breaking_events(res.series, cfg)
        nan = float("nan")
        first = events[0] if events else {"time": nan, "length": nan, "distance": nan}
        t = np.asarray(res.series["time"], dtype=float)
        h = -np.asarray(res.series["structure_fx"], dtype=float)
        before = t <= first["time"] if events else np.ones(len(t), dtype=bool)
        peak = float(np.max(h[before])) if before.any() else nan
        started = before & (h > 0.01 * peak)
        window = before & (t >= t[np.argmax(started)]) if started.any() else before
        mean = float(np.mean(h[window])) if window.any() else nan
        if "structure_water_fx" in res.series:
            water_share = float(np.mean(-np.asarray(res.series["structure_water_fx"], dtype=float)[window]))
        else:
            water_share = nan
        leaks = float(np.max(res.series["water_leaks"])) if "water_leaks" in res.series else nan
        end_leaks = leaks_at_end(cfg, runs / case / label)
        rows.append(["buoyancy (Eq. 11)" if depth is None else "particles", nan if depth is None else depth,
                     nan if depth is None else cfg.water.sound_speed,
                     first["time"], first["length"], first["distance"], first["length"] / ss.characteristic(cfg),
                     cfg.setup.reference_breaking_length, peak, mean, water_share, ss.croasdale_breaking_load(cfg),
                     leaks, end_leaks, res.summary["particles"] if "particles" in res.summary else nan,
                     res.summary["wall_seconds"]])
    return write_table(
        results / "sloping_structure_water.md",
        "The first break of level ice against the downward sloping structure (E = 61 MPa, H = 0.04 m, "
        f"V = {cfg.setup.speed:g} m/s, dx = H/4), with the water by buoyancy alone (the shipped case "
        "sloping-structure: Eq. 11 and the dry top) and as particles (sloping-structure-water: weakly compressible "
        f"SPH at the ice's spacing, the tank's depth as given), run to {end_time:g} s. H: the horizontal load on the "
        "structure, the ice's and (with water as particles) the water's; its mean from the first contact to the "
        "break; the water's share: the water's own load on the structure over the same time. Croasdale's "
        "breaking term and the model test's 253 mm are the references of the shipped check."
        + (f" Set: {', '.join(overrides)}." if overrides else ""),
        ["water", "depth [m]", "sound speed [m/s]", "first break time [s]", "breaking length [m]", "crack from the face [m]",
         "length / l_c", "model test [m]", "peak H before it [N/m]", "mean H before it [N/m]",
         "of which the water's [N/m]", "Croasdale H_B [N/m]", "most leaks at an output (the run's count)",
         "leaks at the end (this version's count)", "particles", "wall [s]"], rows, csv=True)


def theory(cases, results: Path) -> Path:
    """Where beam theory puts the first break against the sloping structure, quasi-static, with the water's
    added mass, and with a flooded top (:mod:`icesph.cases.sloping_structure.theory`), for the shipped
    parameter sets, at their ramp and at a ten times slower one."""
    from ...water.buoyancy import up_axis
    from .theory import first_break as beam_first_break

    rows = []
    for name in cases:
        cfg = load_case(name)
        s, m = cfg.setup, cfg.material
        strength = material_from_config(m).plane_strain_tensile_strength()
        for ramp in (s.ramp_time, 10 * s.ramp_time):
            for variant in ("static", "added_mass", "flooded"):
                r = beam_first_break(youngs_modulus=m.youngs_modulus, poisson_ratio=m.poisson_ratio,
                                     thickness=s.thickness, ice_density=m.density, water_density=cfg.water.density,
                                     flexural_strength=strength, slope_angle_deg=s.slope_angle_deg, speed=s.speed,
                                     ramp_time=ramp, gravity=up_axis(cfg.physics.gravity)[1], variant=variant)
                rows.append([name, ramp, variant, r["time"], r["edge_deflection"], r["position"], r["position_lc"]])
    return write_table(
        results / "sloping_theory.md",
        "Beam theory of the first break against the downward sloping structure: a floating semi-infinite beam "
        "whose edge the face pushes down, moment-free, breaking where the hogging moment reaches sigma_b h^2/6. "
        "static: no water inertia; added_mass: the water's inertia by linear potential flow (2.5 m deep); "
        "flooded: no buoyancy gained past the freeboard. Elastic theory: pi/sqrt(8) l_c = 1.11 l_c; "
        "the model test: 0.58 l_c.",
        ["case", "ramp [s]", "variant", "break time [s]", "edge deflection [m]", "largest moment at [m]",
         "at / l_c"], rows, csv=True)


def _breaking_args(p):
    p.add_argument("--cases", nargs="+", default=SETS, help="the cases (default: both shipped sets)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="a case setting for every run (with --tag)")
    p.add_argument("--tag", default="", help="appended to the tables' and the runs' names")


def _first_break_args(p):
    p.add_argument("--spacings", nargs="+", type=float, default=[0.01])
    p.add_argument("--angles", nargs="+", type=float, default=[30.0, 45.0, 60.0], help="slope angles [deg]")
    p.add_argument("--frictions", nargs="+", type=float, default=[0.0],
                   help="friction coefficients of the face [-] (default 0)")
    p.add_argument("--drags", nargs="+", type=float, default=[0.0],
                   help="the water's quadratic drag lambda_2 [1/m] (default 0)")
    p.add_argument("--fracture-energy", type=float, help="G_f [J/m^2]: soften by it")
    p.add_argument("--hourglass", type=float, help="numerics.hourglass (default: the case's)")
    p.add_argument("--end-time", type=float, default=1.6, help="simulated time [s] (default 1.6)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="a case setting for every run")
    p.add_argument("--tag", default="", help="appended to the table's name")


STUDIES = [
    Study("breaking", "the shipped cases at full length: breaking events and loads", _breaking_args,
          lambda a: breaking(a.cases, a.results, a.runs, a.device, a.set, a.tag), "runs"),
    Study("first-break", "the first break against resolution, slope, friction and drag", _first_break_args,
          lambda a: first_break(a.spacings, a.angles, a.results, a.runs, a.device, a.case, a.fracture_energy,
                                a.hourglass, a.frictions, a.tag, a.end_time, a.set, a.drags),
          "runs/sloping-first-break"),
    Study("water", "the first break with water as particles beside buoyancy alone",
          lambda p: (p.add_argument("--depths", nargs="+", type=float, default=[0.6],
                                    help="the water's depths [m] (default the case's 0.6)"),
                     p.add_argument("--end-time", type=float, default=1.6, help="simulated time [s] (default 1.6)"),
                     p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                                    help="a case setting for every run")),
          lambda a: water(a.depths, a.results, a.runs, a.device, a.end_time, a.set), "runs/sloping-structure-water"),
    Study("theory", "where beam theory puts the first break (no run)",
          lambda p: p.add_argument("--cases", nargs="+", default=SETS, help="the cases (default: both shipped sets)"),
          lambda a: theory(a.cases, a.results), "runs"),
]


def main(argv=None, case: str = CASE) -> int:
    return study_main(case, __doc__, STUDIES, argv)


if __name__ == "__main__":
    raise SystemExit(main())
