r"""Level ice against a downward sloping structure (paper Sec. 5.3, Figs. 9-11; model tests Lu et al. 2013).

A floating sheet of thickness H (2D, plane strain) starts at its draft with the hydrostatic stress state
(:mod:`icesph.water`); its far end is clamped. A rigid structure whose face leans over the ice at
``slope_angle_deg`` from the horizontal (a downward-breaking slope: the face's normal points at the ice and
down) moves into the sheet at ``speed`` (ramped up over ``ramp_time``). The sheet's edge is pushed down
along the face, the sheet bends, breaks, and the broken pieces turn down along the face and pile up under
the structure.

Measured, written by the run:

* the ice load on the structure, ``structure_fx``, ``structure_fy`` (Eq. 10): the horizontal load
  :math:`H = -f_x` (the ice pushes the structure back) and the vertical :math:`V = f_y`;
* the water floods the broken pieces but not the intact sheet (``water.dry_top``,
  :mod:`icesph.water.buoyancy`): the mask follows the sheet found by the monitor every 5 ms of simulated
  time, whatever the output interval;
* the breaking events, from the accumulated plastic strain field by :class:`BreakingMonitor`: particles
  fully softened (:math:`c = c_R`) are cracked; the intact particles connected (lattice neighbours in the
  reference configuration) form pieces, the biggest in the far quarter of the sheet is the sheet (should
  the clamped end crack too, the sheet is still found), and ``front_x0`` is the mean over the
  sheet's rows of its foremost particle's reference x. A breaking event is a jump of ``front_x0`` by more
  than the thickness (a crack through the depth cuts a piece off; crushing at the contact eats the front a
  particle at a time); the piece's length is the jump (its length in the reference configuration, which
  small strains leave unchanged). ``pieces`` counts the broken-off pieces at least H long.

References, printed by the check:

* the first breaking length of the model test (about 253 mm for E = 61 MPa, sigma_b = 53 kPa; the paper's
  SPH gave 297 mm, 17% long), against the broken piece's length and against the crack's distance from the
  face at the waterline (the paper's measure, ``distance`` of :func:`breaking_events`), and the
  characteristic length :math:`l_c = (Eh^3/(12(1-\nu^2)\rho_w g))^{1/4}`; elastic theory puts the largest
  moment of a floating semi-infinite beam under an edge load at
  :math:`\pi/(4\beta) = (\pi/\sqrt8)\,l_c = 1.11 l_c`, above 90% of it from 0.70 to 1.62 l_c
  (:func:`elastic_band`); the check shows, as context and not as a pass, where :mod:`.theory` (the beam
  at the case's speed and ramp, quasi-static) breaks it: 1.155 l_c for the shipped case (the first break
  is not converged in the resolution, see :func:`check`);
* the breaking term of Croasdale's 2D model (ISO 19906, A.8.2.4.4.2):
  :math:`H_B = 0.68\,\xi\,\sigma_f(\rho_w g h^5/E)^{1/4}`, :math:`\xi = (\sin\alpha + \mu\cos\alpha)/(\cos\alpha -
  \mu\sin\alpha)` with the face's ``friction_coefficient`` :math:`\mu` (Coulomb friction,
  :class:`icesph.state.Body`; 0 by default, frictionless): the vertical edge load that breaks
  a semi-infinite beam on the Winkler foundation (:math:`V = \sigma_f h^2\beta/(6 \cdot 0.3224)`, Hetenyi)
  turned into a horizontal load by the slope.

The slope angle, the structure's depth and the sheet length are not published for these tests; ours are
case keys, with defaults documented in ``case.toml``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ...bodies import Polygon, shape_normals, shell_particles
from ...builder import lattice_box
from ...errors import CaseError
from ...materials import material_from_config
from ...state import Body
from ...water import characteristic_length, floating_draft, hydrostatic_stress
from ...water.buoyancy import up_axis
from ...water.tank import check_damping_clear, water_reach
from ..common import CaseBuild, CheckResult, Monitor
from ..level_ice import floating_case

__all__ = ["build", "check", "postprocess", "QUICK", "BreakingMonitor", "breaking_events",
           "croasdale_breaking_load", "cycle_loads", "elastic_band"]

#: the quick variant (tests): the shipped case up to just past its first break (at t = 0.99 s). A shorter
#: sheet is no cheaper: at 1.2 m its clamped end cracks, at 1.6 m the first crack stops one row short of
#: the bottom, pinned in compression, until past 1.5 s.
QUICK = ["time.end_time=1.1", "time.snapshot_interval=0.55"]


def _geometry(cfg):
    s, dx = cfg.setup, cfg.numerics.spacing
    ny = max(1, int(round(s.thickness / dx)))
    nx = max(1, int(round(s.sheet_length / dx)))
    h = ny * dx
    draft = floating_draft(h, cfg.material.density, cfg.water.density)
    bottom = cfg.water.level - draft
    tan_a = math.tan(math.radians(s.slope_angle_deg))
    # the face crosses the water surface at x = 0; the sheet's top corner starts half a spacing off it
    x_edge = (bottom + h - cfg.water.level) / tan_a + 0.5 * dx
    return dict(h=h, nx=nx, ny=ny, bottom=bottom, x_edge=x_edge, x_end=x_edge + nx * dx, tan_a=tan_a)


def characteristic(cfg) -> float:
    g = up_axis(cfg.physics.gravity)[1]
    m = cfg.material
    return characteristic_length(m.youngs_modulus, m.poisson_ratio, _geometry(cfg)["h"], cfg.water.density, g)


def elastic_band(fraction: float = 0.9) -> tuple[float, float]:
    """Where the moment of the edge-loaded floating beam, proportional to exp(-beta x) sin(beta x), stays
    above ``fraction`` of its largest value (at beta x = pi/4), in units of l_c = sqrt(2)/beta."""
    f = lambda z: math.exp(-z) * math.sin(z)  # noqa: E731
    target = fraction * f(math.pi / 4)

    def root(a, b):  # f - target changes sign once on [a, b]
        for _ in range(80):
            m = 0.5 * (a + b)
            if (f(a) - target) * (f(m) - target) <= 0:
                b = m
            else:
                a = m
        return 0.5 * (a + b)

    return root(0.0, math.pi / 4) * math.sqrt(2.0), root(math.pi / 4, math.pi) * math.sqrt(2.0)


def croasdale_breaking_load(cfg) -> float:
    """H_B of Croasdale's 2D model with the face's friction coefficient [N/m], with the material's
    plane-strain tensile strength as the flexural strength."""
    g = up_axis(cfg.physics.gravity)[1]
    mat = material_from_config(cfg.material)
    h = _geometry(cfg)["h"]
    a, mu = math.radians(cfg.setup.slope_angle_deg), cfg.setup.friction_coefficient
    xi = (math.sin(a) + mu * math.cos(a)) / (math.cos(a) - mu * math.sin(a))
    return 0.68 * xi * mat.plane_strain_tensile_strength() * (cfg.water.density * g * h**5 / mat.youngs_modulus) ** 0.25


class BreakingMonitor(Monitor):
    """``front_x0``: the mean over the sheet's rows of the reference x of its foremost intact particle [m];
    ``pieces``: broken-off pieces of intact ice at least H long (module docstring)."""

    columns = ["front_x0", "pieces"]

    def __init__(self, x0: np.ndarray, spacing: float, x_edge: float, bottom: float, nx: int, ny: int,
                 softened_strain: float):
        self.nx, self.ny = nx, ny
        self.i = np.rint((x0[:, 0] - x_edge) / spacing - 0.5).astype(int)
        self.j = np.rint((x0[:, 1] - bottom) / spacing - 0.5).astype(int)
        if self.i.min() < 0 or self.i.max() >= nx or self.j.min() < 0 or self.j.max() >= ny:
            raise ValueError("the sheet's particles are not on its lattice")
        self.x_of_i = x_edge + (np.arange(nx) + 0.5) * spacing
        self.softened = softened_strain
        self.min_piece = ny * ny
        #: the particles of the intact sheet at the last :meth:`sheet_mask` (the ones whose top stays dry)
        self.sheet = np.ones(len(self.i), dtype=bool)

    def labels(self, eps_p: np.ndarray) -> np.ndarray:
        """Connected components of the intact cells on the (nx, ny) lattice, 4-neighbour links: -1 for a
        cracked cell, else the smallest flat index of its component."""
        nx, ny = self.nx, self.ny
        intact = np.zeros((nx, ny), dtype=bool)
        intact[self.i, self.j] = eps_p < self.softened
        big = nx * ny
        lab = np.where(intact, np.arange(big).reshape(nx, ny), big)
        while True:
            new = lab.copy()
            new[1:, :] = np.minimum(new[1:, :], lab[:-1, :])
            new[:-1, :] = np.minimum(new[:-1, :], lab[1:, :])
            new[:, 1:] = np.minimum(new[:, 1:], lab[:, :-1])
            new[:, :-1] = np.minimum(new[:, :-1], lab[:, 1:])
            new = np.where(intact, new, big)
            if np.array_equal(new, lab):
                break
            lab = new
        return np.where(intact, lab, -1)

    def _sheet(self, lab: np.ndarray) -> np.ndarray | None:
        """The sheet on the (nx, ny) lattice: the biggest intact set in the far quarter (None: none left)."""
        far = lab[(3 * self.nx) // 4:]
        ids, counts = np.unique(far[far >= 0], return_counts=True)
        return None if len(ids) == 0 else lab == ids[np.argmax(counts)]

    def sheet_mask(self, eps_p: np.ndarray) -> np.ndarray:
        """The particles of the intact sheet (bool over the solid) at plastic strain ``eps_p``."""
        sheet = self._sheet(self.labels(eps_p))
        self.sheet = np.zeros(len(self.i), dtype=bool) if sheet is None else sheet[self.i, self.j]
        return self.sheet

    def sample(self, arrays: dict) -> dict[str, float]:
        lab = self.labels(arrays["eps_p"])
        sheet = self._sheet(lab)
        if sheet is None:
            self.sheet = np.zeros(len(self.i), dtype=bool)
            return {"front_x0": float("nan"), "pieces": 0.0}
        self.sheet = sheet[self.i, self.j]
        rows = sheet.any(axis=0)
        first = np.argmax(sheet, axis=0)  # the foremost sheet cell of each row
        front = float(np.mean(self.x_of_i[first[rows]]))
        ids, counts = np.unique(lab[(lab >= 0) & ~sheet], return_counts=True)
        return {"front_x0": front, "pieces": float(np.sum(counts >= self.min_piece))}


def build(cfg, builder) -> CaseBuild:
    g = floating_case(cfg, "sloping-structure", 2)
    s, dx, w, m = cfg.setup, cfg.numerics.spacing, cfg.water, cfg.material
    if s.friction_coefficient * math.tan(math.radians(s.slope_angle_deg)) >= 1.0 - 1.0e-9:
        raise CaseError(
            f"setup.friction_coefficient = {s.friction_coefficient!r}: on a {s.slope_angle_deg:g} deg face the "
            f"ice jams (mu tan(angle) >= 1); expected mu < {1.0 / math.tan(math.radians(s.slope_angle_deg)):.4g}"
        )
    geo = _geometry(cfg)
    h, bottom = geo["h"], geo["bottom"]
    top = bottom + h
    if s.structure_height <= top - w.level or s.structure_depth <= w.level - bottom:
        raise CaseError(
            f"setup.structure_height = {s.structure_height!r}, setup.structure_depth = {s.structure_depth!r}: the face "
            f"must reach above the ice's top ({top - w.level:.4g} m) and below its bottom ({w.level - bottom:.4g} m)"
        )
    x_lo = -s.structure_depth / geo["tan_a"] - s.structure_width  # the structure's rear at t = 0
    check_damping_clear(cfg, x_lo, geo["x_end"], "the structure and the ice sheet")
    x = lattice_box([geo["x_edge"], bottom, 0.0], [geo["x_end"], top, 0.0], dx, 2)
    carried = 0.0 if w.model == "particles" else w.density  # simulated water carries the sheet by its pressure
    stress = hydrostatic_stress(x[:, 1], top, w.level, m.density, carried, g, 2, m.poisson_ratio)
    builder.add_solid(x, stress=stress)
    ncl = max(3, int(round(s.clamp_length / dx)))
    clamp = lattice_box([geo["x_end"], bottom, 0.0], [geo["x_end"] + ncl * dx, top, 0.0], dx, 2)
    builder.add_body(Body(name="clamp", kind="clamp"),
                     clamp, None)
    # the structure: a parallelogram whose ice-side face runs from (x_lo, -D) up to (x_hi, +T)
    tan_a = geo["tan_a"]
    x_lo, x_hi = -s.structure_depth / tan_a, s.structure_height / tan_a
    zl, zh = w.level - s.structure_depth, w.level + s.structure_height
    poly = Polygon(((x_lo, zl), (x_hi, zh), (x_hi - s.structure_width, zh), (x_lo - s.structure_width, zl)))
    # three layers for the ice; with water as particles, deepened to its kernel's reach at its spacing
    pts, spacing, thickness = shell_particles(poly, dx, 2, 3, *water_reach(cfg))
    motion = (((0.0, 0.0, 0.0, 0.0), (s.ramp_time, s.speed, 0.0, 0.0)) if s.ramp_time > 0
              else ((0.0, s.speed, 0.0, 0.0),))
    mu = s.friction_coefficient
    builder.add_body(Body(name="structure", motion=motion, contact="coulomb" if mu > 0 else "frictionless",
                          friction_coefficient=mu), pts, shape_normals(poly, pts, dx, 2), spacing=spacing, shape=poly,
                     thickness=thickness)
    mat = material_from_config(m)
    monitor = BreakingMonitor(x, dx, geo["x_edge"], bottom, geo["nx"], geo["ny"], mat.softened_strain)
    # the mask follows the sheet every 5 ms of simulated time: 1/40 of the time the structure takes to advance
    # a spacing (dx / V = 0.22 s) and 1/75 of the heave period of a broken piece (2 pi sqrt(rho_i H /
    # (rho_w g)) = 0.38 s), the time it takes a flooded piece to respond; it was the output interval (also
    # 5 ms), so the shipped runs are unchanged, but now time.output_interval no longer changes the physics
    if w.model == "particles":  # the water's own free surface: no dry top to keep
        return CaseBuild(monitors=[monitor])
    return CaseBuild(monitors=[monitor], dry_top=monitor.sheet_mask, dry_top_interval=0.005)


# -- measurements ------------------------------------------------------------------------------------------
def breaking_events(series, cfg) -> list[dict]:
    """The breaking events: rows where ``front_x0`` jumps by more than H; each with its time [s], the
    length of the broken piece [m], the front's position after it [m] and ``distance``, the crack's
    distance ahead of the structure's face where it crosses the water level [m] (the paper's and the model
    test's measure, "the distance of the initial bending crack from the forefront of the sloping
    structure": the piece's length less the structure's travel past the sheet's first edge; the sheet's
    own horizontal displacement, a fraction of a millimetre, is left out)."""
    h, dx = _geometry(cfg)["h"], cfg.numerics.spacing
    t, front = series["time"], series["front_x0"]
    travel = series["structure_ux"] if "structure_ux" in series else np.zeros_like(t)
    events = []
    last = front[0]
    for k in range(1, len(t)):
        if not math.isfinite(front[k]):
            break
        if front[k] - last > h:
            # the crack is the new front column's face, half a spacing before its centre; the face
            # crosses the level at x = 0 at t = 0
            events.append({"time": float(t[k]), "length": float(front[k] - last), "front_x0": float(front[k]),
                           "distance": float(front[k] - 0.5 * dx - travel[k])})
        last = max(last, front[k])
    return events


def cycle_loads(series, events) -> list[dict]:
    """Mean and peak horizontal load H = -structure_fx [N/m] over each breaking cycle: from the start to the
    first event, then between consecutive events."""
    t, load = series["time"], -series["structure_fx"]
    edges = [0.0] + [e["time"] for e in events]
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        sel = (t > a) & (t <= b)
        if sel.sum() >= 2:
            out.append({"start": a, "end": b, "mean": float(np.mean(load[sel])), "peak": float(np.max(load[sel]))})
    return out


def _theory_first_break(cfg) -> float:
    """Where the quasi-static beam theory (:mod:`.theory`) puts the first break at the case's parameters [l_c]."""
    from .theory import first_break

    s, m = cfg.setup, cfg.material
    r = first_break(youngs_modulus=m.youngs_modulus, poisson_ratio=m.poisson_ratio, thickness=s.thickness,
                    ice_density=m.density, water_density=cfg.water.density,
                    flexural_strength=material_from_config(m).plane_strain_tensile_strength(),
                    slope_angle_deg=s.slope_angle_deg, speed=s.speed, ramp_time=s.ramp_time,
                    gravity=up_axis(cfg.physics.gravity)[1], variant="static")
    return r["position_lc"]


def check(run_dir, series, cfg) -> list[CheckResult]:
    lc = characteristic(cfg)
    events = breaking_events(series, cfg)
    out = []
    if not events:
        return [CheckResult("first breaking length [m]", float("nan"), cfg.setup.reference_breaking_length,
                            "no breaking event", False)]
    first = events[0]["length"]
    ref = cfg.setup.reference_breaking_length
    if ref > 0:
        err = (first - ref) / ref
        out.append(CheckResult("first breaking length [m]", first, ref,
                               "within 17% (paper's SPH: +17%)", abs(err) < 0.174))
        dist = events[0]["distance"]
        out.append(CheckResult("first crack from the face [m]", dist, ref,
                               "within 17% (paper's SPH: +17%)", abs(dist - ref) / ref < 0.174))
    # Beam theory's own first break at the case's speed and ramp (.theory, quasi-static: 1.155 l_c for the
    # shipped case) as context, not as a pass: the resolution study moved the first break from 0.90 to 0.97
    # to 1.22 l_c at H/4, H/6, H/8 (docs/results/sloping_first_break_gf0.86206.md), not converged, and the
    # theory's own variants at this ramp span 1.155 (static) to 1.77 (the water's added mass) and 1.82 l_c
    # (flooded top; docs/results/sloping_theory.md), so no tolerance about it can be justified yet.
    theory_lc = _theory_first_break(cfg)
    out.append(CheckResult("first breaking length / l_c [-]", first / lc, theory_lc,
                           "context: beam theory (quasi-static)", True, info=True))
    out.append(CheckResult("breaking events [-]", len(events), 2, ">= 2 (breaking repeats)", len(events) >= 2))
    pieces = float(series["pieces"][-1])
    out.append(CheckResult("broken pieces at the end [-]", pieces, 2, ">= 2 (pieces pile up)", pieces >= 2))
    cycles = cycle_loads(series, events)
    hb = croasdale_breaking_load(cfg)
    if cycles:
        mean = float(np.mean([c["mean"] for c in cycles]))
        out.append(CheckResult("mean cycle load H [N/m]", mean, hb, "Croasdale H_B, within x2",
                               0.5 <= mean / hb <= 2.0))
        out.append(CheckResult("first-cycle peak load H [N/m]", cycles[0]["peak"], hb, "Croasdale H_B, within x2",
                               0.5 <= cycles[0]["peak"] / hb <= 2.0))
    return out


def postprocess(run_dir, series, cfg) -> list[Path]:
    """Plots: the ice load against time with the breaking events and the mean load per cycle (Fig. 11),
    and the last snapshot coloured by plastic strain (Fig. 10)."""
    from ...io.plots import plot_plastic_strain, plt, save_figure

    run_dir = Path(run_dir)
    written = []
    events = breaking_events(series, cfg)
    cycles = cycle_loads(series, events)
    hb = croasdale_breaking_load(cfg)
    t = series["time"]
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(t, -series["structure_fx"], lw=0.8, label="horizontal load H")
    ax.plot(t, series["structure_fy"], lw=0.8, alpha=0.7, label="vertical load V")
    for c in cycles:
        ax.plot([c["start"], c["end"]], [c["mean"]] * 2, "k-", lw=2)
    ax.plot([], [], "k-", lw=2, label="mean H per breaking cycle")
    for e in events:
        ax.axvline(e["time"], color="r", lw=0.8, ls=":")
    ax.axhline(hb, color="g", ls="--", lw=1, label=f"Croasdale breaking term {hb:.3g} N/m")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("ice load per metre [N/m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    written.append(save_figure(fig, run_dir / "ice_load.png"))

    mat = material_from_config(cfg.material)
    xlim = (-cfg.setup.structure_depth / _geometry(cfg)["tan_a"] - cfg.setup.structure_width, 4 * characteristic(cfg))
    path = plot_plastic_strain(run_dir, mat.softened_strain, figsize=(10, 3.2), xlim=xlim,
                               water_level=cfg.water.level)
    if path is not None:
        written.append(path)
    return written
