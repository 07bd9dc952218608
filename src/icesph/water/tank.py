r"""Water as particles in a tank: the layout a case starts from, the tank's walls, and the checks before a run.

A ``[water] model = "particles"`` table (:class:`icesph.config.schema.WaterParticlesConfig`) gives the tank:
its inner walls along x (and y in 3D), its bottom ``depth`` below the level and the walls' height above it.
:func:`add_water_tank` then, after the case and its bodies are built,

* fills the tank with water at rest, unless the case laid out its own (the dam break's column): each column
  of the water's lattice (spacing ``dx_w``) runs from the bottom up to the level, or up to the bottom of the
  ice above it, with a whole number of cells whose height is stretched to fit (by under half a cell over the
  column), so that the water touches the bottom and the ice without a gap and the floating ice rests on it
  at its draft; lattice points within half the two spacings of a body particle, or inside a body's shape
  (a hull or a structure: a shell of particles round an empty inside), are left out;
* gives each water particle the hydrostatic density of the linear equation of state,
  :math:`\rho = \rho_0 + \rho_0 g\,(z_w - z)/c_0^2` (:func:`hydrostatic_density`): the pressure is
  :math:`\rho_0 g` times the depth, under the ice too, since floating ice weighs as much as the water it
  displaces, and its mass is that density times its cell's volume;
* adds the tank's walls as a body ``tank`` of dummy particles at the water's spacing, thick enough for the
  water's kernel support (``ceil(2 h_w / dx_w)`` layers), with frictionless contact for the ice.

Bad input stops here with one line naming the key, before any step: water that overlaps the ice or a body,
a body or the ice below the bottom or outside the walls, a body's shell thinner than the water's kernel
reach (``bodies.k.layers``).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

from ..errors import CaseError
from ..state import Body

__all__ = ["add_water_tank", "water_reach", "check_damping_clear", "hydrostatic_density", "fluid_options", "fluid_material", "TANK"]

#: the name of the tank's walls among the bodies
TANK = "tank"


def hydrostatic_density(height, level: float, density: float, gravity: float, sound_speed: float) -> np.ndarray:
    """rho [kg/m^3] of water at rest at ``height`` (n,) below the surface ``level`` [m]:
    rho0 (1 + g (level - z) / c0^2) (the linear equation of state, :class:`icesph.materials.WeaklyCompressibleFluid`)."""
    depth = level - np.asarray(height, dtype=float)
    return density * (1.0 + gravity * depth / sound_speed ** 2)


def fluid_material(w):
    """The :class:`icesph.materials.WeaklyCompressibleFluid` of a validated ``[water] model = "particles"`` table."""
    from ..materials import WeaklyCompressibleFluid

    return WeaklyCompressibleFluid(density=w.density, sound_speed=w.sound_speed, viscosity_alpha=w.viscosity_alpha,
                                   diffusion=w.diffusion, diffusion_form=w.diffusion_form)


def fluid_options(w):
    """The :class:`icesph.integration.solver.FluidOptions` of a validated particles table."""
    from ..integration.solver import FluidOptions

    lo, hi = w.tank_x
    return FluidOptions(cfl=w.cfl, damping_x=(lo + w.damping_length, hi - w.damping_length),
                        damping_length=w.damping_length, damping_rate=w.damping_rate, settling_rate=w.settling_rate,
                        settling_time=w.settling_time, ice_substeps=w.ice_substeps)


def _axes(dim: int) -> tuple[list[int], int]:
    """The horizontal axes and the vertical one (2D: x | y; 3D: x, y | z)."""
    return ([0], 1) if dim == 2 else ([0, 1], 2)


def water_reach(cfg) -> tuple[float, float | None]:
    """How deep the water's kernel reaches into a body, 2 h_w [m], and the water's spacing [m], for a body a
    case lays itself (a hull, a structure: :func:`icesph.bodies.shell_particles` deepens its shell to it, so
    that the water beside the body has its whole support under the generalised wall condition;
    :func:`add_water_tank` checks it); (0, None) where the water is not simulated."""
    w = cfg.water
    if w is None or w.model != "particles":
        return 0.0, None
    dxw = w.spacing(cfg.numerics.spacing, cfg.case.dimension)
    return 2.0 * w.h_over_dx * dxw, dxw


def check_damping_clear(cfg, lo: float, hi: float, what: str) -> None:
    """A CaseError naming ``water.damping_length`` where the damping zones at the tank's ends reach into
    ``lo <= x <= hi`` [m], the case's working area (``what``: e.g. "the ice sheet"): damping there would take
    energy out of the very motion the case measures."""
    w = cfg.water
    if w is None or w.model != "particles" or not w.damping_length > 0:
        return
    zone_lo, zone_hi = w.tank_x[0] + w.damping_length, w.tank_x[1] - w.damping_length
    if zone_lo > lo or zone_hi < hi:
        raise CaseError(f"water.damping_length = {w.damping_length!r}: the damping zones (x < {zone_lo:.4g} m and "
                        f"x > {zone_hi:.4g} m) reach {what} ({lo:.4g} to {hi:.4g} m); expected them clear of it "
                        f"(a shorter zone, or a longer tank)")


def _tank_walls(w, dx: float, dim: int, layers: int) -> tuple[np.ndarray, np.ndarray]:
    """The dummy particles (k, 3) of the tank's bottom and side walls, cell-centred on the ice's lattice of
    spacing ``dx`` outside the tank's inner box, ``layers`` deep, up to the walls' top, and their outward
    (into the tank) unit normals."""
    horiz, up = _axes(dim)
    spans = [w.tank_x] + ([w.tank_y] if dim == 3 else [])
    bottom = w.level - w.depth
    top = w.level + (w.depth if w.wall_height is None else w.wall_height)
    axes = []
    for (lo, hi) in spans:
        n_in = max(1, int(round((hi - lo) / dx)))
        inner = lo + (np.arange(n_in) + 0.5) * (hi - lo) / n_in
        outer_lo = lo - (np.arange(layers) + 0.5) * dx
        outer_hi = hi + (np.arange(layers) + 0.5) * dx
        axes.append(np.concatenate([outer_lo[::-1], inner, outer_hi]))
    n_up = max(1, int(math.ceil((top - bottom) / dx)))
    vert = np.concatenate([bottom - (np.arange(layers) + 0.5)[::-1] * dx, bottom + (np.arange(n_up) + 0.5) * dx])
    grid = np.meshgrid(*axes, vert, indexing="ij")
    pts = np.zeros((grid[0].size, 3))
    for k, a in enumerate(horiz):
        pts[:, a] = grid[k].ravel()
    pts[:, up] = grid[-1].ravel()
    inside = pts[:, up] > bottom
    for k, a in enumerate(horiz):
        inside &= (pts[:, a] > spans[k][0]) & (pts[:, a] < spans[k][1])
    pts = pts[~inside]
    # the normal points from the wall into the tank: towards the nearest inner face
    normal = np.zeros_like(pts)
    depth_below = bottom - pts[:, up]
    dist = [np.where(depth_below > 0, depth_below, np.inf)]
    dirs = [up]
    sign = [1.0]
    for k, a in enumerate(horiz):
        lo, hi = spans[k]
        d_lo = lo - pts[:, a]
        d_hi = pts[:, a] - hi
        dist += [np.where(d_lo > 0, d_lo, np.inf), np.where(d_hi > 0, d_hi, np.inf)]
        dirs += [a, a]
        sign += [1.0, -1.0]
    dist = np.stack(dist, axis=1)
    # a corner particle (outside along two axes) takes the diagonal towards the corner
    for c in range(dist.shape[1]):
        hit = np.isfinite(dist[:, c])
        normal[hit, dirs[c]] += sign[c]
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    return pts, normal


def _columns(w, dxw: float, dim: int) -> np.ndarray:
    """The water lattice's column centres (m, 3) across the tank (the vertical coordinate 0)."""
    horiz, _ = _axes(dim)
    spans = [w.tank_x] + ([w.tank_y] if dim == 3 else [])
    axes = []
    for lo, hi in spans:
        n = max(1, int(round((hi - lo) / dxw)))
        axes.append(lo + (np.arange(n) + 0.5) * (hi - lo) / n)
    grid = np.meshgrid(*axes, indexing="ij")
    out = np.zeros((grid[0].size, 3))
    for k, a in enumerate(horiz):
        out[:, a] = grid[k].ravel()
    return out


def _fill(w, dxw: float, dim: int, ice: np.ndarray, dx_ice: float) -> tuple[np.ndarray, np.ndarray]:
    """The water particles filling the tank at rest: positions (k, 3) and cell heights (k,) [m]."""
    horiz, up = _axes(dim)
    bottom = w.level - w.depth
    cols = _columns(w, dxw, dim)
    top = np.full(len(cols), float(w.level))
    if len(ice):
        # the ice above a column: its lowest particle within half a water cell of the column's axis
        tree = cKDTree(ice[:, horiz])
        reach = 0.5 * dxw + 0.5 * dx_ice
        for c, near in enumerate(tree.query_ball_point(cols[:, horiz], r=reach * (1.0 - 1e-9), p=np.inf)):
            if near:
                low = float(np.min(ice[near, up])) - 0.5 * dx_ice
                top[c] = min(top[c], low)
    pts, heights = [], []
    for c in range(len(cols)):
        span = top[c] - bottom
        if span < 0.5 * dxw:
            continue
        k = max(1, int(round(span / dxw)))
        dz = span / k
        z = bottom + (np.arange(k) + 0.5) * dz
        p = np.repeat(cols[c][None], k, axis=0)
        p[:, up] = z
        pts.append(p)
        heights.append(np.full(k, dz))
    if not pts:
        return np.zeros((0, 3)), np.zeros(0)
    return np.concatenate(pts), np.concatenate(heights)


def _clear_of(points: np.ndarray, solids: np.ndarray, gap: float) -> np.ndarray:
    """Mask of the ``points`` farther than ``gap`` from every particle in ``solids``."""
    if len(solids) == 0 or len(points) == 0:
        return np.ones(len(points), dtype=bool)
    d, _ = cKDTree(solids).query(points, k=1)
    return d >= gap


def add_water_tank(cfg, builder, g: float, laid: np.ndarray | None = None, velocity=None) -> dict:
    """Add the water of ``cfg`` (``[water] model = "particles"``) and the tank's walls to ``builder``, after
    the case's own particles and bodies (module text); ``laid``: the water's positions (k, 3) where the case
    lays out its own (on the water's lattice), else the tank is filled; ``velocity``: the water's velocity at
    t = 0 (k, 3) [m/s] as a function of its positions (k, 3) [m] (None: at rest). Returns what the run reports of it
    (counts and spacings) and the bodies' shapes by body index (``shapes``: the leak count's inside test).
    One-line CaseErrors name the key."""
    w = cfg.water
    dim = builder.dim
    horiz, up = _axes(dim)
    dx = builder.spacing
    dxw = w.spacing(dx, dim)
    hw = w.h_over_dx * dxw
    # the tank's walls are laid at the water's spacing: they serve the water (a wall as fine as the ice's would
    # give each water particle near it (2 h_w / dx)^dim of them: over 300 in a 3D corner at the ratio 2)
    layers = max(2, int(math.ceil(2.0 * max(hw, builder.smoothing_length) / dxw - 1e-9)))
    bottom = w.level - w.depth
    spans = [w.tank_x] + ([w.tank_y] if dim == 3 else [])
    keys = ["water.tank_x", "water.tank_y"]

    ice = builder.solid_positions()
    bodies = builder.dummy_positions()
    for label, pts in (("the ice", ice), ("the bodies", bodies)):
        if not len(pts):
            continue
        low = float(np.min(pts[:, up])) - 0.5 * dx
        # a clearance of two water cells, so that water flows under the lowest of them
        if low < bottom + 2.0 * dxw - 1e-9 * dxw:
            raise CaseError(f"water.depth = {w.depth!r}: {label} reach {w.level - low:.4g} m below the level; expected "
                            f"the bottom below them by a clearance of two water cells (a depth of at least "
                            f"{w.level - low + 2.0 * dxw:.4g} m)")
        for k, a in enumerate(horiz):
            lo, hi = spans[k]
            if float(np.min(pts[:, a])) - 0.5 * dx < lo - 1e-9 * dx or float(np.max(pts[:, a])) + 0.5 * dx > hi + 1e-9 * dx:
                raise CaseError(f"{keys[k]} = {list(spans[k])!r}: {label} reach from {float(np.min(pts[:, a])):.4g} to "
                                f"{float(np.max(pts[:, a])):.4g} m along {'xy'[k]}; expected them inside the tank")

    laid_by_case = laid is not None
    if laid_by_case:
        water = np.asarray(laid, dtype=float).reshape(-1, 3)
        heights = np.full(len(water), dxw)
    else:
        water, heights = _fill(w, dxw, dim, ice, dx)
        # no water inside a body (a hull or a structure is a shell of particles round an empty inside)
        inside = np.zeros(len(water), dtype=bool)
        for shape in builder.body_shapes:
            if shape is not None and len(water):
                inside |= np.asarray(shape.depth(water, dim)) > 0.0
        water, heights = water[~inside], heights[~inside]
    solids = np.concatenate([ice, bodies]) if len(bodies) else ice
    gap = 0.45 * (dx + dxw)
    clear = _clear_of(water, solids, gap)
    if laid_by_case:
        if not len(water):
            raise CaseError("setup: the case lays out no water particle")
        if not clear.all():
            k = int(np.argmin(clear))
            p = water[k]
            raise CaseError(f"setup: the case's water overlaps the ice or a body at ({p[0]:.4g}, {p[1]:.4g}, {p[2]:.4g}) m "
                            f"(closer than {gap:.3g} m to a solid particle)")
    else:
        water, heights = water[clear], heights[clear]
        if not len(water):
            raise CaseError(f"water.depth = {w.depth!r}: no water particle of spacing {dxw:.4g} m fits in the tank")
    outside = water[:, up] < bottom
    for k, a in enumerate(horiz):
        outside |= (water[:, a] < spans[k][0]) | (water[:, a] > spans[k][1])
    if outside.any():
        p = water[int(np.argmax(outside))]
        raise CaseError(f"setup: the case's water reaches outside the tank at ({p[0]:.4g}, {p[1]:.4g}, {p[2]:.4g}) m "
                        f"(water.tank_x, water.tank_y, water.depth)")
    rho = hydrostatic_density(water[:, up], w.level, w.density, g, w.sound_speed)
    builder.add_water(water, rho, material=fluid_material(w), spacing=dxw, volume=heights * dxw ** (dim - 1),
                      h_over_dx=w.h_over_dx, kernel=w.kernel,
                      velocity=None if velocity is None else velocity(water))
    # every shell as deep as the water's kernel reaches: a [[bodies]] table's by its layers, a case's own by
    # the depth it gave (shell_particles deepens it to that)
    keys = {b.name: k for k, b in enumerate(cfg.bodies)}
    for body, depth in zip(builder.bodies, builder.body_thickness):
        if depth is None or depth >= 2.0 * hw - 1e-9 * dx:
            continue
        if body.name in keys:
            k = keys[body.name]
            need = int(math.ceil(2.0 * hw / dx - 1e-9))
            raise CaseError(f"bodies.{k}.layers = {cfg.bodies[k].layers!r}: the water's kernel reaches 2 h_w = "
                            f"{2.0 * hw:.4g} m into a body; expected at least {need} layers of {dx:g} m")
        raise CaseError(f"setup: the body {body.name!r} is a shell {depth:.4g} m deep; the water's kernel reaches "
                        f"2 h_w = {2.0 * hw:.4g} m into it (the case lays too few layers for its water)")

    walls, normals = _tank_walls(w, dxw, dim, layers)
    index = builder.add_body(Body(name=TANK), walls, normals, spacing=dxw)
    shapes = {b: sh for b, sh in enumerate(builder.body_shapes) if sh is not None}
    return {"water_particles": len(water), "water_spacing": dxw, "tank_particles": len(walls), "tank_layers": layers,
            "axes": horiz, "spans": [tuple(sp) for sp in spans], "up": up, "bottom": bottom, "index": index,
            "spacing": dxw, "shapes": shapes}


def thin_ice_note(model, gravity) -> str | None:
    """A line for the run's log where the water, coarser than the ice, reaches past the ice's thinnest column
    (2 h_w above the column's height along the up axis): the far face's columns (icesph.sph.fluid) then stand
    in for the ice that is not there, and a floe still leaves its draft by more than at equal spacing
    (docs/results/hydrostatic_tank_coarse_floe.md); else None."""
    from .buoyancy import up_axis

    ph = model.water
    if ph is None or not model.solid_count or not ph.spacing > model.spacing * (1.0 + 1e-9):
        return None
    up = int(np.argmax(np.abs(up_axis(gravity)[0])))
    x0 = np.asarray(model.particle_x0.numpy(), dtype=float)[:model.solid_count]
    dx = model.spacing
    horiz = [a for a in range(model.dim) if a != up]
    # columns by their lattice cell across the up axis (lattice_columns' rule, on every horizontal axis)
    _, col = np.unique(np.round(2.0 * x0[:, horiz] / dx).astype(np.int64), axis=0, return_inverse=True)
    col = col.ravel()
    top = np.full(col.max() + 1, -np.inf)
    bottom = np.full(col.max() + 1, np.inf)
    np.maximum.at(top, col, x0[:, up])
    np.minimum.at(bottom, col, x0[:, up])
    thinnest = float(np.min(top - bottom)) + dx
    reach = 2.0 * ph.smoothing_length
    if reach <= thinnest * (1.0 + 1e-9):
        return None
    return (f"note: the water's kernel reaches 2 h_w = {reach:.4g} m, past the ice's thinnest column "
            f"({thinnest:.4g} m through): columns of ghost ice above its top face stand in for the ice that is not "
            f"there, a floe on such water still leaves its draft by more than on water at the ice's spacing "
            f"(docs/results/hydrostatic_tank_coarse_floe.md), and a floe awash takes the columns' push on top of "
            f"the water's; water.spacing_ratio = 1 or a finer numerics.spacing keeps the reach within the ice")
