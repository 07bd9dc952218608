r"""A line load moving at a steady speed over a floating ice sheet (2D, the ice-road problem of Davys, Hosking
& Sneyd 1985 and Squire et al. 1996): the steady deflection under it against the thin plate on water of finite
depth with the water's inertia (:mod:`icesph.water.moving_load`), the buoyancy model's beside it.

A sheet of length L and thickness h floats at its draft on water of depth d (as particles, in a tank with
damping zones at its ends; or on the buoyancy model, Eq. 11, for comparison). A downward line load P, spread
evenly over a strip of width 2a at ``load_start_x``, comes on at ``load_start`` over ``load_ramp``, and the
sheet settles under it at rest (the water's motion relaxed until ``water.settling_time``): the deflection at
rest. At ``move_start`` the strip starts to move along +x, its speed rising linearly to U over ``accel_time``
(:meth:`icesph.builder.ModelBuilder.add_moving_load`: each particle carries the share of the strip its cell
covers, so the load moves smoothly through the lattice). A load that accelerates slowly sends out little;
what it does send out runs away from it, since every free flexural-gravity wave is faster than c_min > U, and
in the load's frame the response becomes steady: the deflection at speed.

What is measured (:class:`LoadFrameProfile`, at each output): the sheet's deflection under the strip's centre
less the mean of its deflections 4 l_c ahead of and behind it (the mid-plane's, interpolated between the
particle columns). The shoulders take out what the closed form, an infinite sheet on an infinite sea, does not
have: the sheet's settling on the water (a uniform sinking by a fraction of a spacing), the rise of the tank's
whole level under the load, and the long waves of the tank. The closed form is taken the same way:
:math:`\Delta = w(0) - \tfrac12 (w(4 l_c) + w(-4 l_c))`. The check holds the deflection at speed to the closed
form, and its ratio to the same run's deflection at rest to the closed forms' ratio: the speed's effect alone,
whatever the sheet's stiffness at this spacing.

Why these numbers: the floating beam's sheet (E = 1 MPa, h = 40 mm, l_c = 0.156 m, P = 4.34 N/m, 1 mm at
rest) on the flexural wave's 0.2 m of water (0.164 m under the sheet); at U = c_min / 2 the water's inertia
adds 27% to the deflection under the load, the plate's own 1.4% (the buoyancy model's critical speed is 3.6
m/s): the speed effect of water is twenty times what the buoyancy model can show. The strip stands 5.1 l_c
from the sheet's end and stops 5.6 l_c from the other.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ...builder import lattice_box, lattice_columns
from ...errors import CaseError
from ...measures import Monitor
from ...water import floating_draft, hydrostatic_stress
from ...sph.loads import load_travel
from ...water.moving_load import minimum_phase_speed, moving_load_deflection
from ..common import CaseBuild, CheckResult
from ..flexural_wave.theory import rigidity
from ..level_ice import floating_case

__all__ = ["build", "check", "postprocess", "QUICK", "SHOULDER", "DEFLECTION_TOLERANCE", "STEADY",
           "BUOYANCY_CONTEXT_DEPTH", "parameters", "references", "deflections", "LoadFrameProfile"]

#: the quick variant: the shipped case itself (340 s of CPU), which the test suite does not run. Nothing cheaper
#: reads true: at h/2 water leaks into the sheet, and a shorter run has not shed the start's transient
QUICK: list[str] = []

#: the shoulders where the deflection is taken from, ahead of and behind the load [l_c]
SHOULDER = 4.0
#: the check's bar: the steady deflection, and its ratio to the deflection at rest, within this fraction of the
#: closed form's (the floating beam's 5% against its closed form) [-]
DEFLECTION_TOLERANCE = 0.05
#: the buoyancy model has no depth; the plate on water it is shown beside has the shipped case's [m]
BUOYANCY_CONTEXT_DEPTH = 0.2
#: steady: over the window the deflection moves by at most this fraction of its mean [-]
STEADY = 0.03


def _geometry(cfg) -> tuple[float, float, float, float]:
    """(L, h as laid out, draft, a: the strip's half-width, a whole number of cells) [m]."""
    s, dx = cfg.setup, cfg.numerics.spacing
    nx = max(2, int(round(s.length / dx / 2)) * 2)
    ny = max(1, int(round(s.thickness / dx)))
    columns = max(1, int(round(s.load_width / dx)))
    h = ny * dx
    return nx * dx, h, floating_draft(h, cfg.material.density, cfg.water.density), 0.5 * columns * dx


def parameters(cfg) -> dict:
    """The plate and the water as the closed form takes them: ``rigidity`` D [N m], ``thickness`` h [m],
    ``depth`` under the sheet d [m] (the buoyancy model, whose closed form does not depend on it:
    :data:`BUOYANCY_CONTEXT_DEPTH`), ``lc`` [m], ``half_width`` a [m], ``c_min`` [m/s] (water's inertia
    in), ``g`` [m/s^2]."""
    g = floating_case(cfg, "moving-load", 2)
    m, w = cfg.material, cfg.water
    _, h, draft, a = _geometry(cfg)
    D = rigidity(m.youngs_modulus, m.poisson_ratio, h)
    d = getattr(w, "depth", BUOYANCY_CONTEXT_DEPTH) - draft
    c_min, _ = minimum_phase_speed(D, m.density, h, w.density, g, d)
    return dict(rigidity=D, thickness=h, depth=d, lc=(D / (w.density * g)) ** 0.25, half_width=a, c_min=c_min,
                g=g)


def _delta(cfg, p: dict, speed: float, water_inertia: bool) -> float:
    x = np.array([0.0, SHOULDER * p["lc"], -SHOULDER * p["lc"]])
    w = moving_load_deflection(x, cfg.setup.line_load, p["half_width"], speed, p["rigidity"], cfg.material.density,
                               p["thickness"], cfg.water.density, p["g"], p["depth"], water_inertia)
    return float(w[0] - 0.5 * (w[1] + w[2]))


def references(cfg) -> dict:
    """The closed forms' deflection under the load less its shoulders' mean [m] (module text): ``water`` (the
    water's inertia in), ``buoyancy`` (the plate's own inertia alone: the buoyancy model) at the case's speed,
    and ``static`` (at rest, both)."""
    U, p = cfg.setup.load_speed, parameters(cfg)
    return dict(water=_delta(cfg, p, U, True), buoyancy=_delta(cfg, p, U, False), static=_delta(cfg, p, 0.0, True))


def _load_centre(cfg, t):
    s = cfg.setup
    return s.load_start_x + s.load_speed * load_travel(np.asarray(t, dtype=float) - s.move_start, s.accel_time)


class LoadFrameProfile(Monitor):
    """The sheet's mid-plane deflection (downward positive, since t = 0) under the strip's centre and SHOULDER
    l_c ahead of and behind it [m], and the centre's x [m], interpolated between the particle columns; ``rows``:
    the solid particles of the mid-plane (indices), ``x0`` (k, 3) their positions at t = 0."""

    columns = ["load_x", "w_load", "w_ahead", "w_behind"]

    def __init__(self, rows: np.ndarray, x0: np.ndarray, cfg):
        self.rows = np.asarray(rows)
        x0 = np.asarray(x0, dtype=float)
        self.which, self.xc = lattice_columns(x0, cfg.numerics.spacing)
        self.count = np.bincount(self.which)
        self.y0 = x0[:, 1].copy()
        self.cfg = cfg
        self.reach = SHOULDER * parameters(cfg)["lc"]

    def sample(self, arrays: dict) -> dict[str, float]:
        y = np.asarray(arrays["x"][self.rows, 1], dtype=float)
        w = -np.bincount(self.which, weights=y - self.y0) / self.count
        X = float(_load_centre(self.cfg, arrays["time"]))
        at = np.interp([X, X + self.reach, X - self.reach], self.xc, w)
        return {"load_x": X, "w_load": float(at[0]), "w_ahead": float(at[1]), "w_behind": float(at[2])}


def build(cfg, builder) -> CaseBuild:
    g = floating_case(cfg, "moving-load", 2)
    s, w, m, t = cfg.setup, cfg.water, cfg.material, cfg.time
    dx = cfg.numerics.spacing
    length, h, draft, a = _geometry(cfg)
    p = parameters(cfg)
    if not s.load_speed < p["c_min"]:
        raise CaseError(f"setup.load_speed = {s.load_speed!r}: expected below the minimum phase speed c_min = "
                        f"{p['c_min']:.4g} m/s of this sheet on {p['depth']:.3g} m of water (at and above it waves "
                        f"radiate and no steady deflection exists)")
    if s.load_start + s.load_ramp + s.measure_time > s.move_start + 1e-12:
        raise CaseError(f"setup.move_start = {s.move_start!r}: the load must have risen (load_start + load_ramp = "
                        f"{s.load_start + s.load_ramp:.4g} s) a measure_time ({s.measure_time!r} s) before it moves")
    if s.move_start + s.accel_time + s.measure_time > t.end_time + 1e-12:
        raise CaseError(f"time.end_time = {t.end_time!r}: the run must go on a measure_time ({s.measure_time!r} s) "
                        f"after the load has reached its speed (move_start + accel_time = "
                        f"{s.move_start + s.accel_time:.4g} s)")
    margin = 5.0 * p["lc"]
    x_end = float(_load_centre(cfg, t.end_time))
    if s.load_start_x - margin < -0.5 * length:
        raise CaseError(f"setup.load_start_x = {s.load_start_x!r}: expected at least 5 l_c = {margin:.3g} m from the "
                        f"sheet's end at x = {-0.5 * length:.4g} m")
    if x_end + margin > 0.5 * length:
        raise CaseError(f"time.end_time = {t.end_time!r}: the load reaches x = {x_end:.4g} m, closer than 5 l_c = "
                        f"{margin:.3g} m to the sheet's end at x = {0.5 * length:.4g} m")
    particles = w.model == "particles"
    if particles and w.settling_time > s.move_start + 1e-12:
        raise CaseError(f"water.settling_time = {w.settling_time!r}: expected at most setup.move_start = "
                        f"{s.move_start!r} s (the settling relaxes the water's motion, and with it its inertia)")
    if particles:
        lo, hi = w.tank_x
        if -0.5 * length < lo or 0.5 * length > hi:
            raise CaseError(f"water.tank_x = {list(w.tank_x)!r}: the sheet (x from {-0.5 * length:.4g} to "
                            f"{0.5 * length:.4g} m) must lie inside the tank")
    bottom = w.level - draft
    x = lattice_box([-0.5 * length, bottom, 0.0], [0.5 * length, bottom + h, 0.0], dx, 2)
    # water as particles carries the sheet by its pressure: the ice's stress is then its weight alone
    stress = hydrostatic_stress(x[:, 1], bottom + h, w.level, m.density, 0.0 if particles else w.density, g, 2,
                                m.poisson_ratio)
    builder.add_solid(x, stress=stress)
    builder.add_moving_load(np.ones(len(x), bool), (0.0, -s.line_load, 0.0), a, s.load_speed, s.load_start_x,
                            (s.load_start, math.inf), s.load_ramp, s.move_start, s.accel_time)
    mid = np.abs(x[:, 1] - (bottom + 0.5 * h)) <= 0.5 * dx + 1e-12  # the middle row(s): the mid-plane
    return CaseBuild(monitors=[LoadFrameProfile(np.nonzero(mid)[0], x[mid], cfg)])


def _relative(series) -> np.ndarray:
    """The deflection under the load less its shoulders' mean [m], at each sample."""
    return (np.asarray(series["w_load"], dtype=float)
            - 0.5 * (np.asarray(series["w_ahead"], dtype=float) + np.asarray(series["w_behind"], dtype=float)))


def _window(series, lo: float, hi: float) -> dict:
    t = np.asarray(series["time"], dtype=float)
    d = _relative(series)[(t >= lo - 1e-12) & (t <= hi + 1e-12)]
    mean = float(np.mean(d)) if len(d) else float("nan")
    return dict(mean=mean, motion=float(np.ptp(d) / abs(mean)) if len(d) and mean else float("nan"),
                samples=int(len(d)))


def deflections(series, cfg) -> dict:
    """The deflection under the load less its shoulders' mean [m] (module text), ``rest``: over the
    ``measure_time`` before the load moves, and ``speed``: over the run's last ``measure_time``; each with its
    ``mean`` [m], its ``motion`` (range over mean) [-] and the ``samples``; ``amplification``: speed over rest."""
    s = cfg.setup
    t_end = float(np.asarray(series["time"], dtype=float)[-1])
    rest = _window(series, s.move_start - s.measure_time, s.move_start)
    speed = _window(series, t_end - s.measure_time, t_end)
    return dict(rest=rest, speed=speed, amplification=speed["mean"] / rest["mean"])


def check(run_dir, series, cfg) -> list[CheckResult]:
    """The deflection at speed under the load less its shoulders' (module text) within 5% of the closed form of
    its water model (water as particles: the water's inertia in; the buoyancy model: the plate's own inertia
    alone), and its ratio to the same run's deflection at rest within 5% of the closed forms' ratio; the other
    model's figures and the deflection at rest beside them; both steady over their windows; with water as
    particles, no water particle through the sheet or a wall."""
    ref = references(cfg)
    got = deflections(series, cfg)
    particles = cfg.water.model == "particles"
    own, other = ("water", "buoyancy") if particles else ("buoyancy", "water")
    label = {"water": "plate on water, its inertia in", "buoyancy": "buoyancy model: the plate's inertia alone"}
    U = cfg.setup.load_speed
    c_min = parameters(cfg)["c_min"]
    at, rest = got["speed"]["mean"], got["rest"]["mean"]
    ratio = ref[own] / ref["static"]
    out = [CheckResult(f"deflection at U = {U / c_min:.2f} c_min, less its shoulders' [m]", at, ref[own],
                       f"within {DEFLECTION_TOLERANCE:.0%} ({label[own]})",
                       abs(at - ref[own]) <= DEFLECTION_TOLERANCE * ref[own]),
           CheckResult(f"  {label[other]} [m]", at, ref[other], "context", True, info=True),
           CheckResult("over the deflection at rest, same run [-]", got["amplification"], ratio,
                       f"within {DEFLECTION_TOLERANCE:.0%} ({label[own]})",
                       abs(got["amplification"] - ratio) <= DEFLECTION_TOLERANCE * ratio),
           CheckResult(f"  {label[other]} [-]", got["amplification"], ref[other] / ref["static"], "context", True,
                       info=True),
           CheckResult("  deflection at rest [m]", rest, ref["static"], "context", True, info=True)]
    for key, name in (("rest", "at rest"), ("speed", "at speed")):
        out.append(CheckResult(f"deflection's motion over its window {name} [-]", got[key]["motion"], 0.0,
                               f"<= {STEADY:g} (steady)", got[key]["motion"] <= STEADY))
    if particles:
        leaks = float(np.max(series["water_leaks"]))
        out.append(CheckResult("water particles through the ice or a wall [-]", leaks, 0.0, "0", leaks == 0.0))
    return out


def postprocess(run_dir, series, cfg) -> list[Path]:
    """moving_load.png: the deflection under the load less its shoulders' against time, the closed forms'
    steady values beside it, and the two windows (at rest, at speed) shaded."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ref = references(cfg)
    t = np.asarray(series["time"], dtype=float)
    d = _relative(series)
    U, c_min = cfg.setup.load_speed, parameters(cfg)["c_min"]
    fig, ax = plt.subplots(figsize=(7.0, 3.8))
    ax.plot(t, d * 1e3, "k-", lw=1.4, label=f"icesph, water {'as particles' if cfg.water.model == 'particles' else 'by buoyancy'}")
    for key, colour, style, label in (("water", "C0", "--", "plate on water (its inertia in)"),
                                      ("buoyancy", "C3", ":", "buoyancy model (the plate's inertia alone)"),
                                      ("static", "0.5", "-", "at rest")):
        ax.axhline(ref[key] * 1e3, color=colour, ls=style, lw=1.0, label=f"{label}: {ref[key] * 1e3:.3f} mm")
    s = cfg.setup
    for lo in (s.move_start - s.measure_time, t[-1] - s.measure_time):
        ax.axvspan(lo, lo + s.measure_time, color="0.9", zorder=0)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(f"w(load) - mean w(load $\\pm$ {SHOULDER:g} l_c) [mm]")
    ax.set_title(f"Line load moving at U = {U:.3g} m/s = {U / c_min:.2f} c_min over floating ice")
    ax.legend(loc="lower right", fontsize=8, frameon=False)
    fig.tight_layout()
    path = Path(run_dir) / "moving_load.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return [path]
