r"""An icebreaker in level ice: the breaking pattern and the ice resistance (paper Sec. 5.4, Figs. 13-18).

The parametric Araon-like hull (:mod:`icesph.bodies.hull`, 1:20 model), or your own closed mesh
(``[setup.ship] type = "mesh"``: :mod:`icesph.cases.icebreaker.ship`, docs/howto/own-hull.md), is towed at a
constant speed along +x into a level sheet (x from 0 to ``sheet_length``, y across, z up; docs/design.md)
that floats at its draft with the hydrostatic stress (:mod:`icesph.cases.level_ice`), clamped on every edge
but the one the ship enters (the paper: "the edges of level ice, except the one interacting with ship, are
fixed"). The ice is the paper's Drucker-Prager model with cohesion softening (crack band,
``material.fracture_energy``), floating by Eq. 11 with the dry top of the intact sheet (broken pieces flood).
The hull is a body of dummy particles with Coulomb friction (``setup.friction_coefficient``).

Measured, written by the run and its check:

* the resistance :math:`R(t) = -F_x`, the ice force on the hull against its course (``ship_fx``); its mean
  over the window after the bow has entered the ice (the stem past the edge by the bow's waterline length:
  :func:`resistance_window`), with a standard error from block averages
  (:func:`icesph.analysis.block_average`), so a run too short shows a large error;
* beside it Lindqvist's (1989) and Riska et al.'s (1997) estimates for the same hull (its angles, and for a
  mesh hull its waterline length, beam, bow and midbody lengths, measured on the mesh) and ice
  (:mod:`icesph.resistance`), as ratios, and every figure at full scale by Froude;
* the breaking pattern: ice broken (fully softened) at the bow, the pieces broken off the sheet
  (:class:`icesph.cases.level_ice.SheetPieces`) against l_c, the open channel's width behind the bow
  against the beam.

What the paper does not give is a key with a default stated in ``case.toml``: Poisson ratio, softening,
hull-ice friction, where the ship starts. The full case (several million particles at H/4) is for a GPU;
``icebreaker-reduced`` is a sheet a CPU can take, and says what it gives up.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ...analysis import block_average
from ...bodies import TriangleMesh, shape_normals, shell_particles
from ...errors import CaseError
from ...materials import material_from_config
from ...state import Body
from ...water import characteristic_length
from ...water.buoyancy import up_axis
from ...water.tank import check_damping_clear, water_reach
from ..common import CaseBuild, CheckResult, ForceZone
from ..level_ice import SheetPieces, add_floating_sheet, floating_case
from .ship import MeshHull, describe, hull_frame_mesh, ship_for_ice

__all__ = ["build", "check", "details", "postprocess", "QUICK", "resistance_window", "resistance",
           "resistance_parts", "hull_zones", "estimates", "collect_sweeps", "has_window", "window_length",
           "contact_resistance"]

#: the quick variant (tests): a small sheet at H/2, the bow's first 0.5 m of hull, 0.25 s of contact
QUICK = ["setup.sheet_length=0.8", "setup.start_gap=0.08", "setup.sheet_width=1.2", "setup.hull_keep_length=0.5", "numerics.spacing=0.02",
         "time.end_time=0.25", "time.output_interval=0.005",
         "time.snapshot_interval=0.125"]


def _ship_x0(s) -> float:
    """x of the hull's own origin at t = 0, so that the stem at the waterline is ``start_gap`` before x = 0."""
    return -s.start_gap - s.ship.stem_x


def _anchor(cfg, counts) -> np.ndarray:
    """The cells of the sheet's lattice along its clamped edges (the intact sheet is what holds to them);
    the far quarter when none is clamped."""
    anchor = np.zeros(counts, dtype=bool)
    edges = cfg.setup.clamped_edges
    if not edges:
        anchor[(3 * counts[0]) // 4:] = True
    if "x+" in edges:
        anchor[-1] = True
    if "y-" in edges:
        anchor[:, 0] = True
    if "y+" in edges:
        anchor[:, -1] = True
    return anchor


#: the ship's body index in snapshots that do not name their bodies (:func:`icesph.io.snapshots.body_index`):
#: the last, since the build adds it after the clamps
SHIP_INDEX = -1


def hull_surface(cfg) -> TriangleMesh:
    """The hull's surface at t = 0, placed where the case starts it (stem ``start_gap`` before the ice)."""
    s = cfg.setup
    return TriangleMesh.from_trimesh(hull_frame_mesh(s.ship), label="setup.ship",
                                     translate=(_ship_x0(s), 0.0, cfg.water.level - s.ship.draft))


def resistance_window(cfg) -> tuple[float, float]:
    """(start, end) [s] of the resistance average: from the moment the stem has gone the bow's waterline
    length past the ice edge (the whole bow in the ice, the paper's "completely entered") to the end of the
    run, or to the moment the stem comes within two beams of the far clamp, whichever is first."""
    s = cfg.setup
    start = (s.start_gap + s.ship.bow_length) / s.speed
    end = min(cfg.time.end_time, (s.start_gap + s.sheet_length - 2.0 * s.ship.beam) / s.speed)
    return start, end


def window_length(cfg) -> float:
    """How long a sheet the resistance window needs [m]: the bow's waterline length in the ice with the stem
    still two beams short of the far clamp (:func:`resistance_window`). A shorter sheet (the quick variant's)
    has no window whatever the run's length."""
    return cfg.setup.ship.bow_length + 2.0 * cfg.setup.ship.beam


def has_window(cfg) -> bool:
    """Whether the sheet is long enough for a resistance window (:func:`window_length`)."""
    return cfg.setup.sheet_length > window_length(cfg)


def contact_resistance(series) -> dict:
    """R = -ship_fx from the first sample with a force on the hull to the end: ``first`` [s], ``mean`` and
    ``peak`` [N] (nan without contact). What a run without a resistance window shows of R."""
    t, r = np.asarray(series["time"], float), -np.asarray(series["ship_fx"], float)
    touched = np.nonzero(r != 0.0)[0]
    if not len(touched):
        return {"first": math.nan, "mean": math.nan, "peak": math.nan}
    sel = slice(touched[0], None)
    return {"first": float(t[touched[0]]), "mean": float(np.mean(r[sel])), "peak": float(np.max(r[sel]))}


_MEASURED = ", measured on setup.ship.file"


def build(cfg, builder) -> CaseBuild:
    s, dx, m = cfg.setup, cfg.numerics.spacing, cfg.material
    g = floating_case(cfg, "icebreaker", 3)
    if s.sheet_width <= s.ship.beam + 4 * dx:
        raise CaseError(f"setup.sheet_width = {s.sheet_width!r}: expected wider than the hull's beam "
                        f"({s.ship.beam:.4g} m{_MEASURED if isinstance(s.ship, MeshHull) else ''}) and four "
                        f"spacings, or the ship breaks no channel")
    w = cfg.water
    sheet = add_floating_sheet(
        builder, lo=(0.0, -0.5 * s.sheet_width), hi=(s.sheet_length, 0.5 * s.sheet_width), thickness=s.thickness,
        level=w.level, ice_density=m.density, water_density=w.density, gravity=g, poisson_ratio=m.poisson_ratio,
        clamped=tuple(s.clamped_edges), key="setup", water_particles=w.model == "particles")
    if s.ship.draft <= w.level - sheet.bottom:
        raise CaseError(f"setup.ship.draft = {s.ship.draft!r}: the hull does not reach below the ice "
                        f"({w.level - sheet.bottom:.4g} m under the water), so it meets only its edge")
    if w.model == "particles" and s.hull_keep_length > 0:
        raise CaseError(f"setup.hull_keep_length = {s.hull_keep_length!r}: expected 0 with water as particles "
                        f"(the water is laid round the whole hull, so the whole hull must be its wall)")
    x0 = _ship_x0(s)
    mesh = hull_surface(cfg)
    check_damping_clear(cfg, float(np.min(mesh.vertices[:, 0])), s.sheet_length, "the hull and the ice sheet")
    # three layers for the ice; with water as particles, deepened to its kernel's reach at its spacing
    pts, spacing, thickness = shell_particles(mesh, dx, 3, 3, *water_reach(cfg))
    keep = pts[:, 2] < w.level + s.hull_top_margin
    if s.hull_keep_length > 0:
        keep &= pts[:, 0] > -s.start_gap - s.hull_keep_length
    pts, spacing = pts[keep], spacing[keep]
    from scipy.spatial import cKDTree

    gap, _ = cKDTree(sheet.positions).query(pts, k=1, distance_upper_bound=2.0 * builder.smoothing_length)
    if np.any(np.isfinite(gap)):
        raise CaseError(f"setup.start_gap = {s.start_gap!r}: the hull starts inside the ice or within the kernel's "
                        f"reach of it (a hull particle {float(np.min(gap)):.3g} m from the ice, closer than "
                        f"2h = {2 * builder.smoothing_length:.3g} m); expected a larger gap")
    body = Body(name="ship", velocity=(s.speed, 0.0, 0.0), contact="coulomb" if s.friction_coefficient > 0 else
                "frictionless", friction_coefficient=s.friction_coefficient,
                moment_reference=(x0, 0.0, w.level))  # midship on the centreline, at the waterline
    builder.add_body(body, pts, shape_normals(mesh, pts, dx, 3), (mesh.vertices, mesh.faces), spacing=spacing,
                     shape=mesh, thickness=thickness)
    monitor = SheetPieces(sheet.positions, dx, sheet.lo, sheet.counts, material_from_config(m).softened_strain,
                          anchor=_anchor(cfg, sheet.counts), solid_count=len(sheet.positions), min_piece=sheet.counts[-1] ** 2)
    if w.model == "particles":  # the water's own free surface: no dry top to keep
        return CaseBuild(monitors=[monitor], force_zones=hull_zones(cfg))
    # the intact sheet keeps its dry top, updated every 5 ms of simulated time (as the sloping cases)
    return CaseBuild(monitors=[monitor], dry_top=monitor.sheet_mask, dry_top_interval=0.005,
                     force_zones=hull_zones(cfg))


#: the hull's parts whose share of R is recorded (:func:`hull_zones`), as (column prefix, what it is)
HULL_ZONES = (("ship_bow", "the bow (stem to shoulder)"), ("ship_side", "the sides aft of the shoulder"),
              ("ship_bottom", "the bottom aft of the shoulder"))


def hull_zones(cfg) -> list[ForceZone]:
    """The hull in three parts that add up to it: the bow (forward of the shoulder at t = 0, where the ice is
    broken and turned down), and aft of it the sides and the bottom (outward normal more than 45 deg below
    the horizontal: the flat bottom and the lower bilge), where the broken pieces are pushed along."""
    shoulder = -cfg.setup.start_gap - cfg.setup.ship.bow_length  # the shoulder's x at t = 0

    def bow(x, n):
        return x[:, 0] > shoulder

    def side(x, n):
        return (x[:, 0] <= shoulder) & (n[:, 2] >= -math.sqrt(0.5))

    def bottom(x, n):
        return (x[:, 0] <= shoulder) & (n[:, 2] < -math.sqrt(0.5))

    return [ForceZone(name, "ship", select) for (name, _), select in zip(HULL_ZONES, (bow, side, bottom))]


# -- measurements ------------------------------------------------------------------------------------------
def resistance(series, cfg) -> dict:
    """R = -ship_fx [N] over the window (:func:`resistance_window`): mean, standard error, window."""
    start, end = resistance_window(cfg)
    t, r = np.asarray(series["time"], float), -np.asarray(series["ship_fx"], float)
    out = block_average(t, r, start, end, cfg.setup.blocks)
    out.update(start=start, end=end, drift=float("nan"))
    sel = (t >= start) & (t <= end)
    if math.isfinite(out["mean"]) and out["mean"] != 0.0:
        # the change of R across the window from a straight-line fit, over the mean: block averages tell a
        # noisy series from a steady one, not a series that still climbs (it only spreads their means)
        out["drift"] = float(np.polyfit(t[sel], r[sel], 1)[0] * (end - start) / out["mean"])
    return out


def resistance_parts(series, cfg) -> tuple[dict[str, float], tuple[float, float]]:
    """Each hull part's mean share of R [N] (:data:`HULL_ZONES`) over the window's samples that record them,
    and the span (first, last) [s] of those samples: the whole window, or its end for a run that a version
    recording the parts resumed (its earlier rows hold nan). ({}, (nan, nan)) where no sample has them."""
    start, end = resistance_window(cfg)
    t = np.asarray(series["time"], float)
    if any(f"{name}_fx" not in series for name, _ in HULL_ZONES):
        return {}, (math.nan, math.nan)
    cols = {name: -np.asarray(series[f"{name}_fx"], float) for name, _ in HULL_ZONES}
    sel = (t >= start) & (t <= end) & np.all([np.isfinite(c) for c in cols.values()], axis=0)
    if not sel.any():
        return {}, (math.nan, math.nan)
    return {name: float(np.mean(c[sel])) for name, c in cols.items()}, (float(t[sel][0]), float(t[sel][-1]))


def estimates(cfg) -> dict:
    """Lindqvist's and Riska's resistance [N] for the case's hull (angles measured on its mesh), ice and
    speed, at model scale; the bending strength is the Drucker-Prager cone's uniaxial tensile strength."""
    from ...resistance import IceSheet, lindqvist, riska_model_scale

    s, m = cfg.setup, cfg.material
    mat = material_from_config(m)
    ship = ship_for_ice(s.ship)
    ice = IceSheet(thickness=s.thickness, flexural_strength=mat.uniaxial_tensile_strength(),
                   youngs_modulus=m.youngs_modulus, friction=s.friction_coefficient, poisson_ratio=m.poisson_ratio,
                   density=m.density, water_density=cfg.water.density)
    return {"lindqvist": lindqvist(ship, ice, s.speed).total,
            "riska": riska_model_scale(ship, s.thickness, s.speed, s.scale)}


def _last_snapshot(run_dir):
    import h5py

    snaps = sorted((Path(run_dir) / "snapshots").glob("snap_*.h5"))
    if not snaps:
        return None
    with h5py.File(snaps[-1], "r") as f:
        return {k: f[k][...] for k in ("position", "displacement", "plastic_strain", "body")} | {
            "time": float(f.attrs["time"])}


def breaking(run_dir, cfg) -> dict:
    """From the last snapshot: the fully softened ice within a beam of the stem's path (cracked at the bow),
    the channel's width (twice the smallest |y| of the intact sheet over the stations the whole bow has
    passed) over the beam, and the pieces' median size (square root of their plan area) over l_c."""
    snap = _last_snapshot(run_dir)
    s, dx = cfg.setup, cfg.numerics.spacing
    if snap is None:
        return {}
    ice = snap["body"] < 0
    x0 = (snap["position"] - snap["displacement"])[ice]
    eps = snap["plastic_strain"][ice]
    softened = material_from_config(cfg.material).softened_strain
    stem = -s.start_gap + s.speed * snap["time"]
    path = (x0[:, 0] < stem + 2 * dx) & (np.abs(x0[:, 1]) < s.ship.beam)
    out = {"cracked_at_bow": int(np.sum(path & (eps >= softened))), "stem_x": stem}
    # the sheet and its pieces, as the monitor finds them
    counts = (int(round(s.sheet_length / dx)), int(round(s.sheet_width / dx)), max(1, int(round(s.thickness / dx))))
    lo = np.array([0.0, -0.5 * counts[1] * dx, x0[:, 2].min() - 0.5 * dx])
    mon = SheetPieces(x0, dx, lo, counts, softened, anchor=_anchor(cfg, counts), min_piece=counts[-1] ** 2)
    mon.sample({"eps_p": eps})
    lab, _ = mon.labels(eps)  # the sheet's particles are the whole ice here
    sheet_id = lab[mon.index][mon.sheet]
    sheet_id = int(sheet_id[0]) if len(sheet_id) else -1
    sizes = np.bincount(lab.ravel())[1:]
    ids = np.nonzero(sizes >= counts[-1] ** 2)[0] + 1
    ids = ids[ids != sheet_id]
    lc = characteristic_length(cfg.material.youngs_modulus, cfg.material.poisson_ratio, counts[-1] * dx,
                               cfg.water.density, up_axis(cfg.physics.gravity)[1])
    out["pieces"] = len(ids)
    out["piece_size_over_lc"] = (float(np.median(np.sqrt(sizes[ids - 1] / counts[-1]) * dx)) / lc
                                 if len(ids) else float("nan"))
    # pieces pushed down along the hull: ice more than H below the intact sheet's bottom, and ice down at the
    # bilge (deeper than half the draft: only a piece that the hull turned and slid down its side gets there)
    z, bottom = snap["position"][ice, 2], cfg.water.level - s.thickness * cfg.material.density / cfg.water.density
    out["submerged"] = int(np.sum(z < bottom - s.thickness))
    # particles thrown out of the crushing at the stem: outside the sheet's plan by more than 2h
    xy, reach = snap["position"][ice, :2], 2.0 * cfg.numerics.h_over_dx * dx
    out["thrown"] = int(np.sum((xy[:, 0] < -reach) | (xy[:, 0] > s.sheet_length + reach)
                               | (np.abs(xy[:, 1]) > 0.5 * s.sheet_width + reach)))
    out["ice"] = int(ice.sum())
    out["at_bilge"] = int(np.sum(z < cfg.water.level - 0.5 * s.ship.draft))
    behind = x0[:, 0] < stem - s.ship.bow_length
    if behind.any():
        intact_behind = mon.sheet & behind
        half = float(np.min(np.abs(x0[intact_behind, 1]))) if intact_behind.any() else 0.5 * s.sheet_width
        out["channel_over_beam"] = 2.0 * half / s.ship.beam
    return out


def check(run_dir, series, cfg) -> list[CheckResult]:
    """Ice broken at the bow; the resistance's mean over the window with its standard error, settled; the
    resistance against Lindqvist (aim: 0.67 to 1.5 times); the channel and the pieces, as context. On a sheet
    too short for a window (the quick variant's) what such a run can show instead: the bow breaks ice and the
    ice resists it (R > 0 from the first contact); :func:`details` says what it leaves to a run with a window."""
    out = []
    b = breaking(run_dir, cfg)
    cracked = b.get("cracked_at_bow", 0)
    out.append(CheckResult("fully softened ice at the bow [-]", cracked, 1, ">= 1 (the bow breaks ice)", cracked >= 1))
    if not has_window(cfg):
        c = contact_resistance(series)
        out.append(CheckResult("R from first contact to the end [N]", c["mean"], 0.0, "> 0 (the ice resists)",
                               c["mean"] > 0.0, "N"))
        return out
    r = resistance(series, cfg)
    est = estimates(cfg)
    if math.isfinite(r["mean"]):
        out.append(CheckResult("mean resistance R [N]", r["mean"], est["lindqvist"], "0.67-1.5 x Lindqvist (aim)",
                               0.67 <= r["mean"] / est["lindqvist"] <= 1.5, "N"))
        out.append(CheckResult("standard error of R / R [-]", r["stderr"] / abs(r["mean"]), 0.0,
                               "< 0.1 (the run was long enough)", r["stderr"] < 0.1 * abs(r["mean"])))
        out.append(CheckResult("change of R across the window / R [-]", r["drift"], 0.0,
                               "|.| < 0.1 (R has settled)", abs(r["drift"]) < 0.1))
    else:
        start, _ = resistance_window(cfg)
        out.append(CheckResult("mean resistance R [N]", float("nan"), est["lindqvist"],
                               f"window opens at {start:.3g} s: run too short", False, "N"))
    if "channel_over_beam" in b:
        c = b["channel_over_beam"]
        out.append(CheckResult("channel width / beam [-]", c, 1.0, "1-1.5 (an open channel)", 1.0 <= c <= 1.5))
    return out


def _no_window_details(series, cfg, est) -> list[str]:
    s = cfg.setup
    c = contact_resistance(series)
    contact = (f"R from the first contact ({c['first']:.3g} s) to the end ({float(series['time'][-1]):.3g} s): mean "
               f"{c['mean']:.4g} N, largest {c['peak']:.4g} N, the bow entering the ice"
               if math.isfinite(c["first"]) else "the hull did not touch the ice")
    return [f"no resistance window on this sheet: it is {s.sheet_length:g} m long, and a window needs the bow's "
            f"waterline length ({s.ship.bow_length:.4g} m) in the ice with the stem still two beams "
            f"({2 * s.ship.beam:.4g} m) short of the far clamp, {window_length(cfg):.4g} m. This run shows the bow "
            f"breaking ice and the ice resisting it; it leaves R's mean over the window, its standard error and "
            f"drift, R against Lindqvist and Riska, the hull's load and the channel's width to a run on a sheet "
            f"that holds a window (icebreaker-reduced, or the full case)",
            f"{contact}; for the whole bow in level ice Lindqvist gives {est['lindqvist']:.4g} N, Riska "
            f"{est['riska']:.4g} N (model scale)"]


def details(run_dir, series, cfg) -> list[str]:
    s = cfg.setup
    r, est, b = resistance(series, cfg), estimates(cfg), breaking(run_dir, cfg)
    lam = s.scale
    if not has_window(cfg):
        lines = _no_window_details(series, cfg, est) + [describe(s.ship)]
        if b:
            lines.append(f"breaking: {b['cracked_at_bow']} fully softened particles along the bow's path, "
                         + (f"{b['pieces']} pieces broken off, median size {b['piece_size_over_lc']:.3g} l_c"
                            if b["pieces"] else "no piece broken off the sheet yet"))
        return lines
    lines = [f"resistance window {r['start']:.4g} to {r['end']:.4g} s (bow entered to end): mean {r['mean']:.4g} N, "
             f"standard error {r['stderr']:.3g} N over {s.blocks} blocks of {r['samples']} samples; "
             f"R changes by {100 * r['drift']:+.1f}% across the window (straight-line fit)",
             f"Lindqvist {est['lindqvist']:.4g} N, Riska {est['riska']:.4g} N (model scale); "
             f"R / Lindqvist = {r['mean'] / est['lindqvist']:.3g}, R / Riska = {r['mean'] / est['riska']:.3g}",
             f"full scale (lambda = {lam:g}): V = {s.speed * math.sqrt(lam):.4g} m/s "
             f"({s.speed * math.sqrt(lam) / (1852 / 3600):.3g} kn), H = {s.thickness * lam:.4g} m, "
             f"R = {r['mean'] * lam**3 / 1e3:.4g} kN, Lindqvist {est['lindqvist'] * lam**3 / 1e3:.4g} kN, "
             f"Riska {est['riska'] * lam**3 / 1e3:.4g} kN", describe(s.ship)]
    parts, (first, last) = resistance_parts(series, cfg)
    if parts:
        total = sum(parts.values())  # the mean of R over the same samples
        whole = first - r["start"] < 2 * cfg.time.output_interval
        span = "the window" if whole else f"{first:.4g} to {last:.4g} s of the window (the rows that record them)"
        lines.append(f"R by hull part over {span} (means of the samples, {total:.4g} N in all): " + ", ".join(
            f"{what} {parts[name]:.4g} N ({100 * parts[name] / total:.0f}%)" for name, what in HULL_ZONES))
    from .hull_load import hull_load

    load = hull_load(run_dir, cfg)
    if load is not None:
        t = np.asarray(series["time"], float)
        span = ((t > load["first"] + 1e-9) & (t <= load["last"] + 1e-9))[1:]
        mean = float(np.average(-np.asarray(series["ship_fx"])[1:][span], weights=np.diff(t)[span]))
        lines.append(f"hull load over {load['first']:.4g} to {load['last']:.4g} s (snapshots; hull_load.png): "
                     f"R = {load['R']:.4g} N from the hull particles' mean forces (timeseries.csv over the same "
                     f"span: {mean:.4g} N); the largest mean pressure "
                     f"{load['peak'] / 1e3:.3g} kPa, on the {load['peak_at'][2]} {load['peak_at'][0]:.3g} m aft of "
                     f"the stem")
    if b:
        lines.append(f"breaking: {b['cracked_at_bow']} fully softened particles along the bow's path, {b['pieces']} "
                     f"pieces broken off, median size {b['piece_size_over_lc']:.3g} l_c"
                     + (f", channel {b['channel_over_beam']:.3g} beams wide" if "channel_over_beam" in b else ""))
        lines.append(f"along the hull: {b['submerged']} ice particles pushed more than H below the sheet, "
                     f"{b['at_bilge']} of them deeper than half the draft (pieces passing under the hull); "
                     f"{b['thrown']} of the {b['ice']} ice particles thrown off the sheet's plan by more than 2h "
                     f"(single particles squeezed out of the crushing at the stem)")
    return lines


def postprocess(run_dir, series, cfg) -> list[Path]:
    """R(t) with the window and its mean (Fig. 17); the window's mean ice load along and on the hull
    (:mod:`icesph.cases.icebreaker.hull_load`); the breaking pattern in plan view at up to four snapshot
    times, and at the end the stern's region in plan and the bow's in perspective from below and from the
    side (``breaking_bow.png``: :mod:`icesph.cases.icebreaker.bow3d`) (Figs. 14, 15), coloured by plastic
    strain."""
    from ...io.plots import plot_sheet, plt, save_figure

    run_dir = Path(run_dir)
    s = cfg.setup
    written = []
    r = resistance(series, cfg)
    t = series["time"]
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(t, -series["ship_fx"], lw=0.8, label="R = -F_x (icesph)")
    if resistance_parts(series, cfg)[0]:
        for k, (name, what) in enumerate(HULL_ZONES):
            ax.plot(t, -series[f"{name}_fx"], lw=0.6, alpha=0.8, color=f"C{k + 3}", label=f"of it on {what}")
    if r["start"] < r["end"]:  # a sheet too short for a window (the quick variant's) has none to shade
        ax.axvspan(r["start"], r["end"], color="0.9", label="averaging window")
    if math.isfinite(r["mean"]):
        ax.axhline(r["mean"], color="k", lw=1.5, label=f"mean {r['mean']:.3g} +- {r['stderr']:.2g} N")
    est = estimates(cfg)
    if has_window(cfg):
        ax.axhline(est["lindqvist"], color="g", ls="--", lw=1, label=f"Lindqvist {est['lindqvist']:.3g} N")
        ax.axhline(est["riska"], color="m", ls=":", lw=1, label=f"Riska {est['riska']:.3g} N")
    else:  # the estimates are for the whole bow in the ice, far above what the bow's entry shows
        ax.set_title(f"no resistance window on this sheet: the bow entering (for the whole bow in the ice "
                     f"Lindqvist gives {est['lindqvist']:.3g} N, Riska {est['riska']:.3g} N)", fontsize=9)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("ice resistance [N] (model scale)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    written.append(save_figure(fig, run_dir / "ice_resistance.png"))
    softened = material_from_config(cfg.material).softened_strain
    snaps = sorted((run_dir / "snapshots").glob("snap_*.h5"))
    # the sheet and the hull's reach, not the few particles thrown far off (counted in the check's details);
    # the side view cuts just outside the hull's side, where the broken ice bends down and slides along it
    sheet_x = (-s.start_gap - 0.5, s.sheet_length + 0.2)
    sheet_y = (-0.5 * s.sheet_width - 0.2, 0.5 * s.sheet_width + 0.2)
    for k, snap in enumerate(snaps[1:][-4:]):
        path = plot_sheet(run_dir, field="plastic_strain", softened_strain=softened, snapshot=snap,
                          name=f"breaking_pattern_{k}.png", xlim=sheet_x, ylim=sheet_y, section=0.6 * s.ship.beam)
        if path is not None:
            written.append(path)
    from .hull_load import plot_hull_load

    path = plot_hull_load(run_dir, cfg)
    if path is not None:
        written.append(path)
    if snaps:
        import h5py

        with h5py.File(snaps[-1], "r") as f:
            stem = -s.start_gap + s.speed * float(f.attrs["time"])
        half = 1.5 * s.ship.beam
        xlim = (stem - s.ship.length_overall - 1.0, stem - s.ship.length_overall + 2.0)
        path = plot_sheet(run_dir, field="plastic_strain", softened_strain=softened, xlim=xlim,
                          ylim=(-half, half), name="breaking_stern.png", section=0.6 * s.ship.beam)
        if path is not None:
            written.append(path)
        from .bow3d import plot_bow_3d

        written.append(plot_bow_3d(run_dir, cfg, snaps[-1]))  # the bow in perspective, from below and the side
    return written


def collect_sweeps(points, out) -> list[Path]:
    """The resistance against speed for every thickness in ``points`` ((config, series, folder) of the
    completed runs of one or more sweeps; :func:`icesph.sweep.collect_all`): ``resistance.md`` (R with its
    standard error, Lindqvist and Riska, their ratios, model and full scale), ``resistance.png`` (the
    paper's Fig. 18: R against V for each thickness, the estimates as lines) and R against the stem's way
    into the ice (``penetration.md``, ``.png``: :mod:`icesph.cases.icebreaker.penetration`), into ``out``."""
    from ...io.atomic import atomic_write_text
    from ...io.plots import plt, save_figure

    out = Path(out)
    rows = []
    for cfg, series, where in points:
        r, est = resistance(series, cfg), estimates(cfg)
        parts, (first, _) = resistance_parts(series, cfg)
        bow = f"{parts['ship_bow'] / sum(parts.values()):.2f}" if parts else "-"
        if parts and first - r["start"] >= 2 * cfg.time.output_interval:
            bow += f" (from {first:.3g} s)"
        rows.append(dict(cfg=cfg, folder=str(where), thickness=cfg.setup.thickness, speed=cfg.setup.speed,
                         mean=r["mean"], stderr=r["stderr"], lindqvist=est["lindqvist"], riska=est["riska"],
                         bow=bow, series=series))
    rows.sort(key=lambda r: (r["thickness"], r["speed"]))
    lines = ["Written by `icesph sweep --collect` for the icebreaker's points: the mean resistance R over the window "
             "after the bow entered the ice, with its block-average standard error, beside Lindqvist's and Riska's "
             "estimates for the same hull and ice; bow / R: the bow's share of R (stem to shoulder; from a time "
             "where a run recorded the hull's parts only from there; - where it did not record them).", "",
             "| H [m] | V [m/s] | V full [kn] | R [N] | +- [N] | Lindqvist [N] | Riska [N] | R / Lindqvist | "
             "R / Riska | R full [kN] | bow / R | run |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lam = r["cfg"].setup.scale
        lines.append(f"| {r['thickness']:g} | {r['speed']:.4g} | {r['speed'] * math.sqrt(lam) / (1852 / 3600):.3g} | "
                     f"{r['mean']:.4g} | {r['stderr']:.2g} | {r['lindqvist']:.4g} | {r['riska']:.4g} | "
                     f"{r['mean'] / r['lindqvist']:.3g} | {r['mean'] / r['riska']:.3g} | "
                     f"{r['mean'] * lam**3 / 1e3:.4g} | {r['bow']} | {r['folder']} |")
    # the thickness's effect at each speed that has more than one thickness
    for speed in sorted({r["speed"] for r in rows}):
        same = [r for r in rows if abs(r["speed"] - speed) < 1e-12]
        if len(same) > 1:
            thin, thick = same[0], same[-1]
            lines.append(f"- V = {speed:.4g} m/s: R at H = {thick['thickness']:g} m over R at {thin['thickness']:g} m: "
                         f"{thick['mean'] / thin['mean']:.3g} (Lindqvist {thick['lindqvist'] / thin['lindqvist']:.3g}, "
                         f"Riska {thick['riska'] / thin['riska']:.3g})")
    if lines[-1].startswith("- "):
        lines.insert(len(lines) - sum(1 for line in lines if line.startswith("- V = ")), "")
    written = [out / "resistance.md"]
    atomic_write_text(written[0], "\n".join(lines) + "\n")
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k, thickness in enumerate(sorted({r["thickness"] for r in rows})):
        mine = [r for r in rows if r["thickness"] == thickness]
        colour = f"C{k}"
        ax.errorbar([r["speed"] for r in mine], [r["mean"] for r in mine], yerr=[r["stderr"] for r in mine],
                    fmt="o", color=colour, capsize=3, label=f"icesph, H = {thickness * 1e3:g} mm")
        cfg = mine[0]["cfg"]
        speeds = np.linspace(0.0, 1.1 * max(r["speed"] for r in mine), 40)
        lind = [estimates(cfg.model_copy(update={"setup": cfg.setup.model_copy(update={"speed": max(v, 1e-9)})}))
                for v in speeds]
        ax.plot(speeds, [e["lindqvist"] for e in lind], "--", color=colour, lw=1, label=f"Lindqvist, {thickness * 1e3:g} mm")
        ax.plot(speeds, [e["riska"] for e in lind], ":", color=colour, lw=1, label=f"Riska, {thickness * 1e3:g} mm")
    ax.set_xlabel("ship speed V [m/s] (model scale)")
    ax.set_ylabel("ice resistance R [N] (model scale)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    written.append(save_figure(fig, out / "resistance.png"))
    from .penetration import write_penetration

    written += write_penetration([(r["cfg"], r["series"]) for r in rows], out)
    return written
