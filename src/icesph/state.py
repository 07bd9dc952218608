"""Model (what does not change during a run) and State (what the time step advances).

Particles are stored as one struct of arrays, and every particle belongs to a phase, which is a contiguous
block of indices: the ice (the deformable solid) ``[0, solid_count)``; the particles of clamps, ice held
at a body's motion, ``[solid_count, strained_count)``; the dummy particles of walls and rigid bodies
``[strained_count, body_end)``, tagged with their body in ``particle_body``; water particles
``[body_end, particle_count)`` (none with the buoyancy model). A kernel runs over the block of its
destination phase, and a pair term is chosen by the pair of phases (:func:`phase_funcs`), so adding a phase
adds kernels and pair terms, not branches inside the existing ones. :class:`Phase` records what a material
phase has of its own: its material, spacing, smoothing length and index range.

:func:`particles_struct`, :func:`bodies_struct` and :func:`fields_struct` (:mod:`icesph.views`) are the
device views the kernels receive: the Model's per-particle arrays with the phase ranges, the bodies' arrays,
and one State's fields.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import warp as wp

from .types import mat_type, numpy_dtype, vec_type
from .views import bodies_struct, fields_struct, particles_struct, phase_funcs

__all__ = ["Body", "Model", "Phase", "State", "particles_struct", "bodies_struct", "fields_struct", "phase_funcs"]


@dataclass(frozen=True, kw_only=True)
class Phase:
    """A material phase: its particles are the indices ``[start, end)``.

    name: ``"ice"`` or ``"water"``; material: its material object (:mod:`icesph.materials`); spacing: its
    initial particle spacing [m]; smoothing_length: its h [m]; kernel: the kernel of its pairs
    (:data:`icesph.sph.kernel_function.KERNELS`; a pair of two phases takes the water's)."""

    name: str
    material: object
    spacing: float
    smoothing_length: float
    start: int
    end: int
    kernel: str = "cubic-spline"

    @property
    def count(self) -> int:
        return self.end - self.start


@dataclass(frozen=True, kw_only=True)
class Body:
    r"""A wall or rigid body made of dummy particles.

    name: used in output columns; velocity: prescribed translation velocity [m/s], shape (3,)
    (zero for a clamp or a fixed wall); motion: optional velocity history instead, rows
    ``(t, vx, vy, vz)`` [s, m/s] with increasing t, interpolated linearly and held before the first and after
    the last row (:mod:`icesph.bodies.motion`); kind: how its particles act on the solid:

    * ``"dummy"``: dummy particles whose stress is interpolated from the solid (paper Eq. 9), with free
      slip. For walls, bearings, slopes and hulls: a body the ice presses on and slides along.
    * ``"clamp"``: solid material held at the body's motion. Its particles keep a stress of their own,
      from their own strain rate, so the solid is built in (zero displacement inside the clamp). Eq. 9's
      interpolated stress carries no moment across a clamped root: it copies the root's stress into the
      wall, so a uniform shear there meets no resistance, and a clamped plate swings about its root.

    contact (dummy bodies): ``"frictionless"`` (default): each ice-body pair force of Eq. 6 is projected on
    the body's outward surface normal at the body particle and kept only where it pushes (no friction, no
    adhesion); ``"coulomb"``: the same unilateral push plus Coulomb friction of coefficient
    ``friction_coefficient``
    (:mod:`icesph.sph.momentum`): each pair pushing with :math:`f_n` also drags the ice particle against its
    sliding on the body by up to :math:`\mu f_n`, and by less where that would reverse the sliding within
    the step, which is sticking; ``"paper"``: the plain Eq. 6/9 pair force. moment_reference: the point
    [m] (3,) at t = 0, moving with the body, that the ice moment on it is taken about (3D; default the
    centroid of its particles). With the paper's coupling the copied stress
    tensor transmits tangential forces too, and where the body's lattice surface is curved (a bearing, a
    hull) the ice locks into its steps at the particle scale: in three-point bending the supports then
    act as pins, not rollers.
    """

    name: str
    velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    motion: tuple[tuple[float, float, float, float], ...] = ()
    kind: str = "dummy"
    contact: str = "frictionless"
    friction_coefficient: float = 0.0
    moment_reference: tuple[float, float, float] | None = None

    def __post_init__(self):
        if self.kind not in ("dummy", "clamp"):
            raise ValueError(f"body {self.name!r}: kind must be 'dummy' or 'clamp', got {self.kind!r}")
        if self.contact not in ("frictionless", "coulomb", "paper"):
            raise ValueError(
                f"body {self.name!r}: contact must be 'frictionless', 'coulomb' or 'paper', got {self.contact!r}")
        mu = self.friction_coefficient
        if not (math.isfinite(mu) and mu >= 0.0):
            raise ValueError(f"body {self.name!r}: friction_coefficient must be a finite number >= 0, got {mu!r}")
        if mu > 0.0 and self.contact != "coulomb":
            raise ValueError(f"body {self.name!r}: friction_coefficient = {mu!r} needs contact = 'coulomb', "
                             f"got contact = {self.contact!r}")
        if self.motion:
            t = np.array([row[0] for row in self.motion], dtype=float)
            if any(len(row) != 4 for row in self.motion) or np.any(np.diff(t) <= 0):
                raise ValueError(f"body {self.name!r}: motion rows must be (t, vx, vy, vz) with increasing t")

    @property
    def unilateral(self) -> bool:
        """Whether the ice-body pair forces are projected on the body's normal and kept where they push."""
        return self.kind == "dummy" and self.contact in ("frictionless", "coulomb")

    def table(self) -> tuple[np.ndarray, np.ndarray]:
        """The velocity history as (times (k,), velocities (k, 3))."""
        if self.motion:
            m = np.asarray(self.motion, dtype=float)
            return m[:, 0], m[:, 1:4]
        return np.zeros(1), np.asarray(self.velocity, dtype=float).reshape(1, 3)

    def velocity_at(self, t: float) -> np.ndarray:
        times, vel = self.table()
        return np.array([np.interp(t, times, vel[:, d]) for d in range(3)])

    def displacement_at(self, t: float) -> np.ndarray:
        """The body's displacement from t = 0 [m] (integral of the velocity history)."""
        times, vel = self.table()
        grid = np.union1d(np.concatenate([[0.0], times[(times > 0) & (times < t)]]), [t])
        v = np.stack([np.interp(grid, times, vel[:, d]) for d in range(3)], axis=1)
        return np.sum(0.5 * (v[1:] + v[:-1]) * np.diff(grid)[:, None], axis=0)


@dataclass(kw_only=True)
class Model:
    """Static description of a particle system on one device.

    dim: 2 (plane strain, per metre of depth) or 3; spacing: initial particle spacing dx [m];
    smoothing_length: h [m]; particle_mass [kg] (per metre in 2D), shape (n,); particle_x0: reference
    positions [m], (n, 3); particle_rho0: the density at t = 0 [kg/m^3], (n,) (the ice's and the bodies'
    reference density; the water's from its hydrostatic pressure); particle_stress0: initial stress [Pa],
    (body_end, 3, 3) (zero unless the case starts from a prestressed state; a numpy array on the host, since
    only :meth:`state` reads it: 36 bytes per particle in float32 that a run does not hold on the device);
    particle_body: -1 for the deformable solid, else the body index, (n,); particle_load: external load as an
    acceleration [m/s^2] acting while ``load_window`` holds, (n, 3) (None for a model without loads);
    load_motion: (x_start [m], speed [m/s], half_width [m], move_start [s], accel_time [s]) of a load that
    moves along x (half_width 0: the load stays where it is): at x_start until move_start, its speed then
    rising linearly to ``speed`` over accel_time; a moving load's particle_load is what a particle takes when
    the strip |x - X(t)| <= half_width covers its whole cell (one ``spacing`` wide about its reference x), and
    a share of it where the strip covers part of the cell;
    particle_normal: the outward surface normal of a body particle
    with unilateral (frictionless or Coulomb) contact, zero elsewhere, (n, 3); body_friction: the Coulomb
    friction coefficient of each body, (bodies,); body_velocity: the bodies' velocities in the current step [m/s],
    (bodies, 3), set from their velocity histories ``body_motion_*`` (rows ``start[b]:start[b+1]``), and
    body_acceleration their accelerations there [m/s^2] (the water's wall pressure takes them).
    body_end: the end of the bodies' block, where the water's begins; water: the water phase (None: no water
    particles). ``spacing``, ``smoothing_length`` and ``material`` are the ice's (the bodies' particles are
    laid at the ice's spacing); ``material`` is None for a case with water and no ice.
    """

    dim: int
    precision: str
    device: str
    spacing: float
    smoothing_length: float
    material: object
    solid_count: int
    strained_count: int
    particle_count: int
    bodies: list[Body]
    particle_mass: wp.array
    particle_x0: wp.array
    particle_rho0: wp.array
    particle_stress0: np.ndarray
    particle_body: wp.array
    particle_load: wp.array | None
    particle_normal: wp.array
    body_velocity: wp.array
    body_friction: wp.array
    body_motion_start: wp.array
    body_motion_time: wp.array
    body_motion_velocity: wp.array
    body_acceleration: wp.array | None = None
    body_end: int | None = None
    water: Phase | None = None
    load_window: tuple[float, float] = (0.0, 0.0)
    load_ramp: float = 0.0
    load_motion: tuple[float, float, float, float, float] = (0.0, 0.0, 0.0, 0.0, 0.0)
    host: dict = field(default_factory=dict)

    def __post_init__(self):
        if self.body_end is None:
            self.body_end = self.particle_count
        if self.body_acceleration is None:
            self.body_acceleration = wp.zeros_like(self.body_velocity)

    @property
    def phases(self) -> dict[str, Phase]:
        """The material phases by name: the ice (if any) and the water (if simulated)."""
        out = {}
        if self.solid_count:
            out["ice"] = Phase(name="ice", material=self.material, spacing=self.spacing,
                               smoothing_length=self.smoothing_length, start=0, end=self.solid_count)
        if self.water is not None:
            out["water"] = self.water
        return out

    @property
    def water_count(self) -> int:
        return self.particle_count - self.body_end

    @property
    def has_loads(self) -> bool:
        """Whether the model's solid carries external loads (``particle_load`` holds one row per particle)."""
        return self.particle_load is not None and self.particle_load.shape[0] == self.particle_count

    def view(self):
        """The device views of this model (:func:`particles_struct`, :func:`bodies_struct`), made once."""
        cached = self.host.get("_views")
        if cached is None:
            F = self.scalar
            p = particles_struct(F)()
            p.mass, p.x0, p.body, p.normal = self.particle_mass, self.particle_x0, self.particle_body, self.particle_normal
            if self.has_loads:
                p.load = self.particle_load
            p.solid_count, p.strained_count = self.solid_count, self.strained_count
            p.body_end, p.count = self.body_end, self.particle_count
            b = bodies_struct(F)()
            b.velocity, b.acceleration, b.friction = self.body_velocity, self.body_acceleration, self.body_friction
            b.motion_start, b.motion_time = self.body_motion_start, self.body_motion_time
            b.motion_velocity = self.body_motion_velocity
            cached = self.host["_views"] = (p, b)
        return cached

    @property
    def scalar(self):
        return wp.float64 if self.precision == "float64" else wp.float32

    @property
    def dummy_count(self) -> int:
        return self.body_end - self.strained_count

    def state(self, velocity: np.ndarray | None = None, like: State | None = None) -> State:
        """A new state at the reference configuration with the initial stress, at rest unless ``velocity`` (n, 3)
        is given. With ``like``: the step's partner of that state, which shares its in-place fields
        (:data:`State.IN_PLACE`) and leaves them as they are."""
        F = self.scalar
        n = self.particle_count
        s = State.allocate(n, F, self.device, like=like, strained=self.body_end)
        wp.copy(s.particle_rho, self.particle_rho0)
        if like is None:
            wp.copy(s.particle_x, self.particle_x0)
            s.particle_stress.assign(self.particle_stress0)
        if velocity is not None:
            s.particle_v.assign(np.asarray(velocity, dtype=numpy_dtype(F)))
        return s


@dataclass(kw_only=True)
class State:
    """Dynamic particle data, advanced by :meth:`icesph.solver.Solver.step`.

    particle_x: positions [m], (n, 3); particle_v: velocities [m/s], (n, 3); particle_a: accelerations of
    the last force evaluation [m/s^2], (n, 3); particle_rho: density [kg/m^3], (n,); particle_stress:
    Cauchy stress, tension positive [Pa], (body_end, 3, 3): the ice's, the clamps' and the dummies' (the
    water's pressure follows from its density: :mod:`icesph.sph.fluid`); particle_eps_p: accumulated
    plastic strain [-], (body_end,) (zero for an elastic material and for dummy particles); step: the step
    counter, (1,) int32 on the device (time = step * dt).
    """

    particle_x: wp.array
    particle_v: wp.array
    particle_a: wp.array
    particle_rho: wp.array
    particle_stress: wp.array
    particle_eps_p: wp.array
    step: wp.array

    FIELDS = ("particle_x", "particle_v", "particle_a", "particle_rho", "particle_stress", "particle_eps_p", "step")

    #: fields that every kernel of a step reads and writes at the thread's own particle only, so the two states
    #: of a run may share them (the step updates them in place: 52 bytes per particle in float32): the
    #: positions (the pair passes read the neighbours' at the mid step or after the update), the stress (the
    #: pair passes read S, not sigma) and the plastic strain. Velocity, acceleration and density are read at
    #: the neighbours while the new ones are written, so each state has its own.
    IN_PLACE = ("particle_x", "particle_stress", "particle_eps_p")

    @classmethod
    def allocate(cls, n: int, F, device, like: State | None = None, strained: int | None = None) -> State:
        """Zeroed arrays; with ``like``, its :data:`IN_PLACE` arrays instead of new ones. ``strained``: the
        length of the stress and plastic strain (the particles before the water's; default all ``n``)."""
        V, M = vec_type(F), mat_type(F)
        k = max(1, n if strained is None else strained)

        def own(name, dtype, size):
            return getattr(like, name) if like is not None else wp.zeros(size, dtype=dtype, device=device)

        return cls(
            particle_x=own("particle_x", V, n),
            particle_v=wp.zeros(n, dtype=V, device=device),
            particle_a=wp.zeros(n, dtype=V, device=device),
            particle_rho=wp.zeros(n, dtype=F, device=device),
            particle_stress=own("particle_stress", M, k),
            particle_eps_p=own("particle_eps_p", F, k),
            step=wp.zeros(1, dtype=wp.int32, device=device),
        )

    def view(self):
        """The device view of this state (:func:`fields_struct`), made once."""
        v = self.__dict__.get("_view")
        if v is None:
            F = self.particle_rho.dtype
            v = fields_struct(F)()
            v.x, v.v, v.a, v.rho = self.particle_x, self.particle_v, self.particle_a, self.particle_rho
            v.stress, v.eps_p, v.step = self.particle_stress, self.particle_eps_p, self.step
            self.__dict__["_view"] = v
        return v

    def copy_from(self, other: State) -> None:
        for name in self.FIELDS:
            dst, src = getattr(self, name), getattr(other, name)
            if dst is not src:
                wp.copy(dst, src)

    def to_numpy(self) -> dict[str, np.ndarray]:
        return {name: getattr(self, name).numpy() for name in self.FIELDS}

