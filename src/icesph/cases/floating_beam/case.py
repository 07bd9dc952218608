r"""A floating elastic beam under a line load: the Winkler foundation of buoyancy (:mod:`icesph.water`).

A sheet of length L and thickness h (2D, plane strain) floats at its draft with the hydrostatic stress
state (:func:`icesph.water.hydrostatic_stress`); a downward line load P [N/m] acts on the particles of a
central strip of width ``load_width`` from t = 0. A linear water drag (``water.drag_linear``, critical for
the heave at :math:`2\sqrt{\rho_w g/(\rho_i h)}`) lets the sheet settle to its static deflection, which
the check compares with the closed form of an infinite beam on the Winkler foundation
:math:`k = \rho_w g` (Hetenyi 1946, :func:`icesph.water.winkler_deflection`), flexural rigidity
:math:`D = Eh^3/(12(1-\nu^2))`. With ``line_load = 0`` the case is a free-floating sheet, which must stay
at rest.

Why these numbers: E = 1 MPa gives :math:`l_c` = 0.156 m, so a 12 :math:`l_c` sheet (the ends' effect on
the centre below 2%) costs 3000 particles at 8 through the thickness, and the wave speed allows a large
time step. Thin-beam theory leaves out shear deformation, which at :math:`h/l_c` = 0.26 adds 1.3% to the
deflection under the load and takes 1.2% off at 2 :math:`l_c` (a stiffer sheet would cut that but cost more
steps): the check compares with the Timoshenko beam on the same foundation
(:func:`icesph.water.timoshenko_winkler_deflection`), Hetenyi's thin beam beside it. P = 4.34 N/m gives a 1 mm deflection,
a quarter of the freeboard, so the sheet's top stays dry and the foundation stays linear.

``floating-beam-water`` (``case_water.toml``) floats the same sheet on water as particles in a tank wider
than it, the load coming on once the sheet has settled on the water; :func:`check` then adds back the rise of
the whole water level (:func:`level_rise`) and holds the deflection against the buoyancy model's at the same
spacing (:func:`buoyancy_twin`) as well as against the closed form.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ...builder import lattice_box
from ...errors import CaseError
from ...water import (characteristic_length, floating_draft, hydrostatic_stress, timoshenko_winkler_deflection,
                      winkler_deflection)
from ...water.buoyancy import up_axis
from ..common import CaseBuild, CheckResult, Probe
from ..level_ice import floating_case

__all__ = ["build", "check", "QUICK", "AT_REST", "AT_REST_DISPLACEMENT", "AT_REST_VELOCITY", "reference_deflection",
           "timoshenko_deflection", "winkler_parameters", "level_rise", "buoyancy_twin", "DEFLECTION_TOLERANCE",
           "MODELS_TOLERANCE", "SETTLED", "QUICKS"]

#: the quick variant: the shipped resolution (at h/6 the centre deflects 7.5% too far, at h/8 4.8%), settled
#: to 0.2% of its final deflection by t = 0.5 s
QUICK = ["time.end_time=0.5", "time.snapshot_interval=0.25"]

#: the quick variant of the sheet on water as particles (``floating-beam-water``): four particles through the
#: sheet and the water, its whole settling
QUICKS = {"floating-beam-water": ["numerics.spacing=0.01", "time.snapshot_interval=1.5"]}

#: the free-floating sheet: no load, no drag; it must stay at rest (tests/test_water.py)
AT_REST = ["setup.line_load=0", "water.drag_linear=0", "numerics.spacing=0.0066667", "time.end_time=0.8",
           "time.snapshot_interval=0.2"]

#: bounds on the free sheet's motion [m], [m/s]: far below what a sheet displaced by 1% of its draft
#: (0.36 mm, 6 mm/s heave) or started without the hydrostatic stress (its weight bounces it at ~1e-2 m/s)
#: would show
AT_REST_DISPLACEMENT = 2.0e-6
AT_REST_VELOCITY = 1.0e-4


def _geometry(cfg):
    s, dx = cfg.setup, cfg.numerics.spacing
    nx = max(2, int(round(s.length / dx / 2)) * 2)
    ny = max(1, int(round(s.thickness / dx)))
    return nx * dx, ny * dx


def winkler_parameters(cfg) -> dict:
    """rigidity D [N m], foundation k [N/m^3], l_c [m] and the loaded half-width a [m] of the case."""
    if cfg.water is None:
        raise CaseError("floating-beam: the case needs a [water] table")
    m, w = cfg.material, cfg.water
    _, g = up_axis(cfg.physics.gravity)
    _, h = _geometry(cfg)
    dx = cfg.numerics.spacing
    columns = max(1, int(round(cfg.setup.load_width / dx / 2)) * 2)
    rigidity = m.youngs_modulus * h**3 / (12.0 * (1.0 - m.poisson_ratio**2))
    return dict(rigidity=rigidity, foundation=w.density * g, half_width=0.5 * columns * dx,
                characteristic_length=characteristic_length(m.youngs_modulus, m.poisson_ratio, h, w.density, g))


def reference_deflection(cfg, x) -> np.ndarray:
    """The static Winkler deflection at x (downward positive) [m]."""
    p = winkler_parameters(cfg)
    return winkler_deflection(x, cfg.setup.line_load, p["half_width"], p["rigidity"], p["foundation"])


def build(cfg, builder) -> CaseBuild:
    g = floating_case(cfg, "floating-beam", 2)
    dx = cfg.numerics.spacing
    length, h = _geometry(cfg)
    w, m = cfg.water, cfg.material
    p = winkler_parameters(cfg)
    draft = floating_draft(h, m.density, w.density)
    bottom = w.level - draft
    x = lattice_box([-0.5 * length, bottom, 0.0], [0.5 * length, bottom + h, 0.0], dx, 2)
    # water as particles carries the sheet by its pressure: the ice's stress is then its weight alone
    carried = 0.0 if w.model == "particles" else w.density
    stress = hydrostatic_stress(x[:, 1], bottom + h, w.level, m.density, carried, g, 2, m.poisson_ratio)
    builder.add_solid(x, stress=stress)
    if cfg.setup.line_load > 0:
        strip = np.abs(x[:, 0]) < p["half_width"]
        builder.add_load(strip, (0.0, -cfg.setup.line_load, 0.0), (cfg.setup.load_start, math.inf))
    mid = bottom + 0.5 * h
    lc = p["characteristic_length"]
    probes = [Probe("uy_0", (0.0, mid, 0.0), 1), Probe("uy_lc", (lc, mid, 0.0), 1),
              Probe("uy_2lc", (2.0 * lc, mid, 0.0), 1), Probe("uy_end", (0.5 * length - 0.5 * dx, mid, 0.0), 1)]

    def reference(t):
        t = np.asarray(t, dtype=float)
        return {f"uy_{k}": np.full_like(t, -float(reference_deflection(cfg, xk)))
                for k, xk in (("0", 0.0), ("lc", lc), ("2lc", 2.0 * lc))}

    return CaseBuild(probes=probes, reference=reference if cfg.setup.line_load > 0 else None,
                     reference_label="static Winkler beam (Hetenyi)")


def timoshenko_deflection(cfg, x) -> np.ndarray:
    r"""The static deflection at x (downward positive) [m] of the Timoshenko beam on the Winkler foundation:
    :func:`reference_deflection` with shear deformation, :math:`S = \kappa G h`, :math:`\kappa = 5/6`
    (:func:`icesph.water.timoshenko_winkler_deflection`)."""
    p = winkler_parameters(cfg)
    m = cfg.material
    _, h = _geometry(cfg)
    shear = 5.0 / 6.0 * m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio)) * h
    return timoshenko_winkler_deflection(x, cfg.setup.line_load, p["half_width"], p["rigidity"], p["foundation"],
                                         shear)


def level_rise(cfg) -> float:
    """The rise of the water level [m] under the line load, water as particles: the load displaces
    P / (rho_w g) of water per metre of sheet, which lifts the level of the whole tank, the sheet with it, by
    that over the tank's width (2D). The check adds it back to the sheet's displacement, so that the
    deflection is the buoyancy model's: the sinking below the water level."""
    w = cfg.water
    _, g = up_axis(cfg.physics.gravity)
    return cfg.setup.line_load / (w.density * g * (w.tank_x[1] - w.tank_x[0]))


def buoyancy_twin(cfg):
    """The case file of the same sheet, load and spacing on the buoyancy model (the shipped ``floating-beam``,
    its water drag and its run length), the reference of the water as particles (:func:`check`)."""
    from ...config import load_case

    s, n, m = cfg.setup, cfg.numerics, cfg.material
    keys = {"setup.length": s.length, "setup.thickness": s.thickness, "setup.line_load": s.line_load,
            "setup.load_width": s.load_width, "numerics.spacing": n.spacing, "numerics.h_over_dx": n.h_over_dx,
            "material.density": m.density, "material.youngs_modulus": m.youngs_modulus,
            "material.poisson_ratio": m.poisson_ratio, "water.density": cfg.water.density,
            "water.level": cfg.water.level}
    return load_case("floating-beam", [f"{k}={v!r}" for k, v in keys.items()] + ["time.snapshot_interval=0.8"])


#: the check's tolerance on the deflection at each of x = 0, l_c, 2 l_c, relative to the Timoshenko beam's
#: deflection at that point [-] (the 5% the floating beam was first asked to meet)
DEFLECTION_TOLERANCE = 0.05
#: water as particles against the buoyancy model at the same spacing (issue 28, item 4: where the water is
#: still the two water models agree): the deflection at each of x = 0, l_c, 2 l_c within this fraction of the
#: buoyancy model's deflection at that point [-]
MODELS_TOLERANCE = 0.02
#: settled: over the last 10% of the run the centre moves by at most this fraction of its final deflection [-]
SETTLED = 5.0e-3


def _deflections(series, k0, lc, lift=0.0) -> dict[float, float]:
    """The deflection [m] (downward positive) at x = 0, l_c, 2 l_c at the run's end since sample k0, plus
    ``lift``."""
    return {xk: -(float(np.asarray(series[name])[-1]) - float(np.asarray(series[name])[k0])) + lift
            for name, xk in (("uy_0", 0.0), ("uy_lc", lc), ("uy_2lc", 2.0 * lc))}


def check(run_dir, series, cfg) -> list[CheckResult]:
    """Static deflection at the centre, at l_c and at 2 l_c against the Timoshenko beam on the Winkler
    foundation, each within 5% of its own value (the thin-beam closed form leaves out the shear deformation,
    which adds 1.3% under the load and takes 1.2% off at 2 l_c for the shipped sheet; Hetenyi's figure is
    shown beside it), and the run settled: the centre still within 0.5% of its final deflection over the last
    10% of the run.

    Water as particles: the deflection is taken from the state the load found (the sheet first settles on the
    water) and the rise of the whole water level (:func:`level_rise`) is added back; besides the closed form,
    each point within 2% of the buoyancy model's at the same spacing (:func:`buoyancy_twin`, run into
    ``run_dir/buoyancy-model`` unless it is there)."""
    lc = winkler_parameters(cfg)["characteristic_length"]
    out = []
    if cfg.setup.line_load == 0:
        worst = float(np.max(np.abs([series[k] for k in ("uy_0", "uy_lc", "uy_2lc", "uy_end")])))
        out.append(CheckResult("max |u_y| of the free sheet [m]", worst, 0.0, f"<= {AT_REST_DISPLACEMENT:g}",
                               worst <= AT_REST_DISPLACEMENT))
        return out
    particles = cfg.water.model == "particles"
    t = np.asarray(series["time"], dtype=float)
    k0 = int(np.searchsorted(t, cfg.setup.load_start, side="right")) - 1
    measured = _deflections(series, k0, lc, level_rise(cfg) if particles else 0.0)
    twin = None
    if particles:
        from ..studies import completed_run

        twin_cfg = buoyancy_twin(cfg)
        res = completed_run(twin_cfg, Path(run_dir) / "buoyancy-model", plots=False)
        twin = _deflections(res.series, 0, lc)
    for xk, w in measured.items():
        ref = float(timoshenko_deflection(cfg, xk))
        out.append(CheckResult(f"deflection at x = {xk / lc:.0f} l_c [m]", w, ref,
                               f"within {DEFLECTION_TOLERANCE:.0%} (Timoshenko)",
                               abs(w - ref) / ref <= DEFLECTION_TOLERANCE))
        out.append(CheckResult(f"  thin-beam (Hetenyi) at {xk / lc:.0f} l_c [m]", w,
                               float(reference_deflection(cfg, xk)), "context", True, info=True))
        if twin is not None:
            out.append(CheckResult(f"  buoyancy model, this spacing, at {xk / lc:.0f} l_c [m]", w, twin[xk],
                                   f"within {MODELS_TOLERANCE:.0%}", abs(w - twin[xk]) / twin[xk] <= MODELS_TOLERANCE))
    u0 = np.asarray(series["uy_0"], dtype=float)[k0:] - float(series["uy_0"][k0])
    tail = u0[int(0.9 * len(u0)):]
    drift = float(np.ptp(tail) / abs(u0[-1])) if len(tail) and u0[-1] != 0 else float("nan")
    out.append(CheckResult("centre's motion over the last 10% [-]", drift, 0.0, f"<= {SETTLED:g} of w(0) (settled)",
                           drift <= SETTLED))
    return out
