"""ModelBuilder: lay out particles on a lattice, add bodies and loads, then finalise onto a device."""

from __future__ import annotations

import os

import numpy as np
import warp as wp

from .state import Body, Model, Phase
from .types import numpy_dtype, scalar_type, vec_type

__all__ = ["ModelBuilder", "lattice_box", "lattice_columns", "TooManyParticles", "MAX_PARTICLES", "WATER_BODY"]

#: the ``body`` tag of water particles in ``Model.host["body"]`` (the ice's is -1, a body's its index)
WATER_BODY = -2

#: the largest particle count a case may ask for before any array is allocated (ICESPH_MAX_PARTICLES)
MAX_PARTICLES = int(float(os.environ.get("ICESPH_MAX_PARTICLES", "5e7")))


class TooManyParticles(ValueError):
    """A geometry would need more particles than MAX_PARTICLES (usually a spacing typed too small)."""


def check_count(counts, spacing: float) -> None:
    total = 1
    for c in counts:
        total *= c
    if total > MAX_PARTICLES:
        raise TooManyParticles(
            f"the geometry would need {total:.3g} particles at a spacing of {spacing!r} m (limit {MAX_PARTICLES:.3g}, "
            f"ICESPH_MAX_PARTICLES)"
        )


def lattice_box(lo, hi, spacing: float, dim: int) -> np.ndarray:
    """Cell-centred lattice points filling the box [lo, hi] (each particle owns a cube of side ``spacing``).

    Returns positions (k, 3); in 2D, z = 0. The box extent is rounded to a whole number of cells.
    """
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    counts = [max(1, int(round((hi[d] - lo[d]) / spacing))) for d in range(dim)]
    check_count(counts, spacing)
    axes = [lo[d] + (np.arange(counts[d]) + 0.5) * spacing for d in range(dim)]
    if dim == 2:
        axes.append(np.zeros(1))
    grid = np.meshgrid(*axes, indexing="ij")
    return np.stack([g.ravel() for g in grid], axis=1)


def lattice_columns(x: np.ndarray, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """The lattice columns (along x) of points x (k, 3) laid at ``spacing`` (cell centres or edges alike):
    each point's column (k,), numbered 0, 1, ... along +x, and each column's x [m]."""
    key = np.round(2.0 * np.asarray(x, dtype=float)[:, 0] / spacing).astype(np.int64)
    keys, which = np.unique(key, return_inverse=True)
    return which, 0.5 * spacing * keys


class ModelBuilder:
    """Collect solid particles, bodies of dummy particles, water particles and loads; :meth:`finalize` makes
    the Model.

    dim: 2 or 3; spacing: particle spacing dx [m] of the ice and the bodies; h_over_dx: smoothing length over
    spacing [-] (every phase's); material: the ice's material (its ``density`` sets the mass of the ice's and
    the bodies' particles); None for a case with water and no ice (the bodies then take the water's density).
    """

    def __init__(self, *, dim: int, spacing: float, h_over_dx: float, material):
        if dim not in (2, 3):
            raise ValueError(f"dimension must be 2 or 3, got {dim}")
        self.dim = dim
        self.spacing = spacing
        self.h_over_dx = h_over_dx
        self.smoothing_length = h_over_dx * spacing
        self.material = material
        #: the water particles: (positions (k, 3), densities at t = 0 (k,), volumes (k,)), material, spacing
        self._water: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self.water_material = None
        self.water_spacing = 0.0
        self._solid: list[np.ndarray] = []
        self._solid_v: list[np.ndarray] = []
        self._solid_stress: list[np.ndarray] = []
        self._dummy: list[np.ndarray] = []
        self._dummy_body: list[np.ndarray] = []
        self._normals: list[np.ndarray] = []
        #: each body's particle spacings (k,) [m] (the builder's, unless the body is laid at another: the tank's
        #: walls and a hull's deep layers at the water's)
        self._body_spacing: list[np.ndarray] = []
        #: each body's shape (anything with ``depth(x, dim)``, positive inside) and the depth of its shell of
        #: particles below its surface [m], where the case gave them (None: not given): the water is not laid
        #: inside a shape, and a shell thinner than the water's kernel reach is an error (:mod:`icesph.water.tank`)
        self.body_shapes: list = []
        self.body_thickness: list[float | None] = []
        self.bodies: list[Body] = []
        self._loads: list[tuple[np.ndarray, np.ndarray]] = []
        #: body name -> (vertices, faces) of the bodies that have a triangle surface (for the output)
        self.surfaces: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        self.load_window = (0.0, 0.0)
        self.load_ramp = 0.0
        #: a moving load's (x_start, speed, half_width, move_start, accel_time) (:class:`icesph.state.Model`'s
        #: load_motion)
        self.load_motion = (0.0, 0.0, 0.0, 0.0, 0.0)

    @property
    def particle_volume(self) -> float:
        return self.spacing**self.dim

    def add_solid(self, positions: np.ndarray, velocity: np.ndarray | None = None,
                  stress: np.ndarray | None = None) -> slice:
        """Add deformable-solid particles, optionally with an initial velocity (3,) or (k, 3) [m/s] and an
        initial stress (k, 3, 3) [Pa] (e.g. :func:`icesph.water.hydrostatic_stress`); returns their index
        range among the solid particles."""
        start = sum(len(p) for p in self._solid)
        positions = np.asarray(positions, dtype=float).reshape(-1, 3)
        self._solid.append(positions)
        v = np.zeros_like(positions) if velocity is None else np.broadcast_to(velocity, positions.shape)
        self._solid_v.append(np.array(v, dtype=float))
        sig = np.zeros((len(positions), 3, 3)) if stress is None else np.asarray(stress, dtype=float)
        if sig.shape != (len(positions), 3, 3):
            raise ValueError(f"initial stress of shape {sig.shape} for {len(positions)} particles")
        self._solid_stress.append(sig)
        return slice(start, start + len(positions))

    def add_body(self, body: Body, positions: np.ndarray, normals: np.ndarray | None = None,
                 surface: tuple[np.ndarray, np.ndarray] | None = None, spacing: float | np.ndarray | None = None,
                 shape=None, thickness: float | None = None) -> int:
        """Add a wall or rigid body made of the dummy particles at ``positions``; returns its index.
        ``normals``: outward unit surface normals at them (:func:`icesph.bodies.shape_normals`), required for
        a dummy body with unilateral (frictionless or Coulomb) contact; ``surface``: its triangle surface
        (vertices, faces), written beside the snapshots (:mod:`icesph.io.surfaces`); ``spacing``: the lattice
        spacing its particles are laid at [m] (default the builder's), which gives them their volume, or each
        particle's (k,) (a shell whose deep layers are at the water's spacing: :func:`~icesph.bodies.shell_particles`);
        ``shape``: what its particles fill (:mod:`icesph.bodies.shapes`), with ``thickness`` the depth of the
        shell of particles below its surface [m] (``layers * spacing`` of :func:`~icesph.bodies.shape_particles`):
        the water tank lays no water inside the shape and checks the shell against the water's kernel."""
        index = len(self.bodies)
        positions = np.asarray(positions, dtype=float).reshape(-1, 3)
        if len(positions) == 0:
            raise ValueError(f"body {body.name!r} has no particles")
        if body.unilateral:
            if normals is None:
                raise ValueError(f"body {body.name!r}: {body.contact} contact needs the surface normals of its particles")
            n = np.asarray(normals, float).reshape(-1, 3)
            if n.shape != positions.shape:
                raise ValueError(f"body {body.name!r}: {len(n)} normals for {len(positions)} particles")
        else:
            n = np.zeros_like(positions)
        self._normals.append(n)
        if surface is not None:
            self.surfaces[body.name] = (np.asarray(surface[0], float), np.asarray(surface[1], np.int32))
        self.bodies.append(body)
        self._dummy.append(positions)
        self._dummy_body.append(np.full(len(positions), index, dtype=np.int32))
        sp = np.broadcast_to(np.asarray(self.spacing if spacing is None else spacing, dtype=float), (len(positions),))
        if not np.all(sp > 0):
            raise ValueError(f"body {body.name!r}: particle spacings must be > 0")
        self._body_spacing.append(sp.copy())
        self.body_shapes.append(shape)
        self.body_thickness.append(None if thickness is None else float(thickness))
        return index

    def add_load(self, selection: np.ndarray, force, window: tuple[float, float], ramp: float = 0.0) -> None:
        """Spread the total ``force`` [N] (per metre in 2D) over the solid particles ``selection`` (a boolean
        mask or index array over the solid), acting for ``window[0] <= t <= window[1]``, rising linearly from
        zero over its first ``ramp`` seconds (0: at once). Every load of a model shares one window and ramp (the
        solver has one): a second load with another is a ValueError, not a silent change of the first one's."""
        window = (float(window[0]), float(window[1]))
        if self.load_motion[2] > 0.0:
            raise ValueError("a moving load is the model's only load: this model has one already")
        if self._loads and (window != self.load_window or float(ramp) != self.load_ramp):
            raise ValueError(
                f"a load acting over {window[0]!r} <= t <= {window[1]!r} s, but the model's loads act over "
                f"{self.load_window[0]!r} <= t <= {self.load_window[1]!r} s: all loads share one time window"
                + ("" if window != self.load_window else f" and ramp ({self.load_ramp!r} s, this one {ramp!r} s)")
            )
        self._loads.append((np.asarray(selection), np.asarray(force, dtype=float)))
        self.load_window = window
        self.load_ramp = float(ramp)

    def add_moving_load(self, selection: np.ndarray, force, half_width: float, speed: float, x_start: float,
                        window: tuple[float, float], ramp: float = 0.0, move_start: float | None = None,
                        accel_time: float = 0.0) -> None:
        """A load ``force`` [N] (per metre in 2D) spread evenly over the strip |x - X(t)| <= ``half_width`` [m]
        of the solid particles ``selection``, acting over ``window`` and rising over ``ramp`` as :meth:`add_load`;
        its centre X stays at ``x_start`` [m] until ``move_start`` [s] (default: ``window[0]``), then moves
        along +x, its speed rising linearly from zero to ``speed`` [m/s] over ``accel_time`` [s]
        (:func:`icesph.sph.loads.load_travel`). Each particle takes the share of the strip that its cell (one
        spacing wide about its reference x) covers, spread over the selected particles of its column by their
        masses, so the particles under the strip carry ``force`` exactly wherever it is. The model's only load."""
        if self._loads:
            raise ValueError("a moving load is the model's only load: this model has one already")
        if not half_width >= 0.5 * self.spacing:
            raise ValueError(f"a moving load's half width {half_width!r} m: expected at least half a spacing "
                             f"({0.5 * self.spacing!r} m), so that the strip always covers a cell")
        self.add_load(selection, force, window, ramp)
        start = float(window[0] if move_start is None else move_start)
        self.load_motion = (float(x_start), float(speed), float(half_width), start, float(accel_time))

    def add_water(self, positions: np.ndarray, density: np.ndarray, *, material, spacing: float,
                  volume: np.ndarray | None = None, h_over_dx: float | None = None,
                  kernel: str = "cubic-spline", velocity: np.ndarray | None = None) -> slice:
        """Add the water particles at ``positions`` (k, 3) [m], on a lattice of ``spacing`` [m], with their
        densities at t = 0 (k,) [kg/m^3] (e.g. hydrostatic: :func:`icesph.water.tank.hydrostatic_density`); each
        gets the mass of its cell, density times its ``volume`` (k,) [m^dim] (default spacing^dim).
        ``material``: the water's (:class:`icesph.materials.WeaklyCompressibleFluid`). One water phase per
        model (:mod:`icesph.water.tank` lays it out). ``h_over_dx``: the water's smoothing length over its
        spacing (default the builder's); ``kernel``: its pairs' kernel (:data:`icesph.sph.kernel_function.KERNELS`);
        ``velocity``: at t = 0, (3,) or (k, 3) [m/s] (default at rest)."""
        positions = np.asarray(positions, dtype=float).reshape(-1, 3)
        density = np.broadcast_to(np.asarray(density, dtype=float), (len(positions),)).copy()
        if volume is None:
            volume = np.full(len(positions), spacing ** self.dim)
        volume = np.broadcast_to(np.asarray(volume, dtype=float), (len(positions),)).copy()
        if self._water is not None:
            raise ValueError("a model has one water phase: add_water was called twice")
        if len(positions) == 0:
            raise ValueError("add_water: no water particles")
        self._water = (positions, density, volume)
        self._water_v = np.zeros_like(positions) if velocity is None else np.array(
            np.broadcast_to(np.asarray(velocity, dtype=float), positions.shape))
        self.water_material = material
        self.water_spacing = float(spacing)
        self.water_h = (h_over_dx or self.h_over_dx) * float(spacing)
        self.water_kernel = kernel
        return slice(0, len(positions))

    def water_positions(self) -> np.ndarray:
        return self._water[0] if self._water is not None else np.zeros((0, 3))

    def dummy_positions(self) -> np.ndarray:
        return np.concatenate(self._dummy) if self._dummy else np.zeros((0, 3))

    def solid_positions(self) -> np.ndarray:
        return np.concatenate(self._solid) if self._solid else np.zeros((0, 3))

    def finalize(self, *, device: str, precision: str = "float64") -> tuple[Model, np.ndarray]:
        """Return the Model on ``device`` and the initial velocities (n, 3) of all particles."""
        F = scalar_type(precision)
        V = vec_type(F)
        dt = numpy_dtype(F)
        solid = self.solid_positions()
        order = sorted(range(len(self.bodies)), key=lambda b: self.bodies[b].kind != "clamp")
        dummy = np.concatenate([self._dummy[b] for b in order]) if order else np.zeros((0, 3))
        dummy_body = [self._dummy_body[b] for b in order]
        normals = np.concatenate([np.zeros((len(solid), 3))] + [self._normals[b] for b in order]
                                 + [np.zeros((len(self.water_positions()), 3))])
        clamp_count = sum(len(self._dummy[b]) for b in order if self.bodies[b].kind == "clamp")
        water_x, water_rho, water_vol = self._water if self._water is not None else (np.zeros((0, 3)),) + (np.zeros(0),) * 2
        x0 = np.concatenate([solid, dummy, water_x])
        ns, n = len(solid), len(x0)
        nb = ns + len(dummy)
        if ns == 0 and self._water is None:
            raise ValueError("the case has no solid particles")
        if ns and self.material is None:
            raise ValueError("the case has ice particles but no ice material")
        rho0 = self.material.density if self.material is not None else self.water_material.density
        mass = np.full(n, rho0 * self.particle_volume)
        start = ns
        for b in order:
            k = len(self._dummy[b])
            mass[start:start + k] = rho0 * self._body_spacing[b] ** self.dim
            start += k
        rho_start = np.full(n, rho0)
        if len(water_x):
            mass[nb:] = water_rho * water_vol
            rho_start[nb:] = water_rho
        body = np.concatenate([np.full(ns, -1, dtype=np.int32)] + dummy_body
                              + [np.full(len(water_x), WATER_BODY, dtype=np.int32)]).astype(np.int32)
        load = np.zeros((n, 3))
        for selection, force in self._loads:
            idx = np.arange(ns)[selection]
            if len(idx) == 0:
                raise ValueError("a load selects no solid particles")
            if self.load_motion[2] > 0.0:
                # a whole cell's share, dx / (2 a) of the force, over its column's selected mass
                which, _ = lattice_columns(x0[idx], self.spacing)
                column_mass = np.bincount(which, weights=mass[idx])
                share = self.spacing / (2.0 * self.load_motion[2])
                load[idx] += force[None, :] * share / column_mass[which][:, None]
            else:
                load[idx] += force / mass[idx].sum()
        stress0 = np.zeros((max(1, nb), 3, 3))
        if ns:
            stress0[:ns] = np.concatenate(self._solid_stress)
        velocity = np.zeros((n, 3))
        if ns:
            velocity[:ns] = np.concatenate(self._solid_v)
        if len(water_x):
            velocity[nb:] = self._water_v
        body_v = np.array([b.velocity_at(0.0) for b in self.bodies] or [[0.0, 0.0, 0.0]], dtype=float)
        velocity[ns:nb] = body_v[body[ns:nb]]
        tables = [b.table() for b in self.bodies] or [(np.zeros(1), np.zeros((1, 3)))]
        motion_start = np.cumsum([0] + [len(t) for t, _ in tables]).astype(np.int32)
        motion_t = np.concatenate([t for t, _ in tables])
        motion_v = np.concatenate([v for _, v in tables])
        water = None
        if len(water_x):
            water = Phase(name="water", material=self.water_material, spacing=self.water_spacing,
                          smoothing_length=self.water_h, start=nb, end=n, kernel=self.water_kernel)
        model = Model(
            dim=self.dim,
            precision=precision,
            device=device,
            spacing=self.spacing,
            smoothing_length=self.smoothing_length,
            material=self.material,
            solid_count=ns,
            strained_count=ns + clamp_count,
            particle_count=n,
            bodies=list(self.bodies),
            particle_mass=wp.array(mass.astype(dt), dtype=F, device=device),
            particle_x0=wp.array(x0.astype(dt), dtype=V, device=device),
            particle_rho0=wp.array(rho_start.astype(dt), dtype=F, device=device),
            particle_stress0=stress0.astype(dt),
            particle_body=wp.array(body, dtype=wp.int32, device=device),
            # none without loads: the momentum pass is then built without them (icesph.sph.params.Features)
            particle_load=wp.array(load.astype(dt), dtype=V, device=device) if self._loads else None,
            particle_normal=wp.array(normals.astype(dt), dtype=V, device=device),
            body_velocity=wp.array(body_v.astype(dt), dtype=V, device=device),
            body_friction=wp.array(np.array([b.friction_coefficient for b in self.bodies] or [0.0], dtype=dt), dtype=F,
                                   device=device),
            body_motion_start=wp.array(motion_start, dtype=wp.int32, device=device),
            body_motion_time=wp.array(motion_t.astype(dt), dtype=F, device=device),
            body_motion_velocity=wp.array(motion_v.astype(dt), dtype=V, device=device),
            body_acceleration=wp.zeros(len(body_v), dtype=V, device=device),
            body_end=nb,
            water=water,
            load_window=self.load_window,
            load_ramp=self.load_ramp,
            load_motion=self.load_motion,
            host={"x0": x0, "body": body, "normal": normals, "mass": mass,
                  "surfaces": {name: (v, f, next(b for b in self.bodies if b.name == name))
                               for name, (v, f) in self.surfaces.items()}},
        )
        return model, velocity
