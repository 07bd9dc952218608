"""Model (what does not change during a run) and State (what the time step advances).

Particles are stored as one struct of arrays. The deformable solid (the ice) comes first, indices
``[0, solid_count)``; then the particles of clamps, ``[solid_count, strained_count)``; then the dummy
particles of walls and rigid bodies, ``[strained_count, particle_count)``; body particles are tagged with
their body in ``particle_body``. Kernels for the solid and for the
dummies are therefore launched over contiguous ranges and never branch on the particle kind.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import warp as wp

from .types import mat_type, numpy_dtype, vec_type

__all__ = ["Body", "Model", "State"]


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
    adhesion); ``"coulomb"``: the same unilateral push plus Coulomb friction of coefficient ``friction``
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
    friction: float = 0.0
    moment_reference: tuple[float, float, float] | None = None

    def __post_init__(self):
        if self.kind not in ("dummy", "clamp"):
            raise ValueError(f"body {self.name!r}: kind must be 'dummy' or 'clamp', got {self.kind!r}")
        if self.contact not in ("frictionless", "coulomb", "paper"):
            raise ValueError(
                f"body {self.name!r}: contact must be 'frictionless', 'coulomb' or 'paper', got {self.contact!r}")
        if not (math.isfinite(self.friction) and self.friction >= 0.0):
            raise ValueError(f"body {self.name!r}: friction must be a finite number >= 0, got {self.friction!r}")
        if self.friction > 0.0 and self.contact != "coulomb":
            raise ValueError(f"body {self.name!r}: friction = {self.friction!r} needs contact = 'coulomb', "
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
    positions [m], (n, 3); particle_rho0: reference density [kg/m^3], (n,); particle_stress0: initial stress
    [Pa], (n, 3, 3) (zero unless the case starts from a prestressed state; a numpy array on the host, since
    only :meth:`state` reads it: 36 bytes per particle in float32 that a run does not hold on the device); particle_body: -1 for the
    deformable solid, else the body index, (n,); particle_load: external load as an acceleration [m/s^2]
    acting while ``load_window`` holds, (n, 3) (one element for a model without loads); particle_normal: the outward surface normal of a body particle
    with unilateral (frictionless or Coulomb) contact, zero elsewhere, (n, 3); body_friction: the Coulomb
    friction coefficient of each body, (bodies,); body_velocity: the bodies' velocities in the current step [m/s],
    (bodies, 3), set from their velocity histories ``body_motion_*`` (rows ``start[b]:start[b+1]``).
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
    particle_load: wp.array
    particle_normal: wp.array
    body_velocity: wp.array
    body_friction: wp.array
    body_motion_start: wp.array
    body_motion_time: wp.array
    body_motion_velocity: wp.array
    load_window: tuple[float, float] = (0.0, 0.0)
    host: dict = field(default_factory=dict)

    @property
    def scalar(self):
        return wp.float64 if self.precision == "float64" else wp.float32

    @property
    def dummy_count(self) -> int:
        return self.particle_count - self.strained_count

    def state(self, velocity: np.ndarray | None = None, like: State | None = None) -> State:
        """A new state at the reference configuration with the initial stress, at rest unless ``velocity`` (n, 3)
        is given. With ``like``: the step's partner of that state, which shares its in-place fields
        (:data:`State.IN_PLACE`) and leaves them as they are."""
        F = self.scalar
        n = self.particle_count
        s = State.allocate(n, F, self.device, like=like)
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
    Cauchy stress, tension positive [Pa], (n, 3, 3); particle_eps_p: accumulated plastic strain [-], (n,)
    (zero for an elastic material and for dummy particles); step: the step counter, (1,) int32 on the device
    (time = step * dt).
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
    def allocate(cls, n: int, F, device, like: State | None = None) -> State:
        """Zeroed arrays; with ``like``, its :data:`IN_PLACE` arrays instead of new ones."""
        V, M = vec_type(F), mat_type(F)
        def own(name, dtype):
            return getattr(like, name) if like is not None else wp.zeros(n, dtype=dtype, device=device)

        return cls(
            particle_x=own("particle_x", V),
            particle_v=wp.zeros(n, dtype=V, device=device),
            particle_a=wp.zeros(n, dtype=V, device=device),
            particle_rho=wp.zeros(n, dtype=F, device=device),
            particle_stress=own("particle_stress", M),
            particle_eps_p=own("particle_eps_p", F),
            step=wp.zeros(1, dtype=wp.int32, device=device),
        )

    def copy_from(self, other: State) -> None:
        for name in self.FIELDS:
            dst, src = getattr(self, name), getattr(other, name)
            if dst is not src:
                wp.copy(dst, src)

    def to_numpy(self) -> dict[str, np.ndarray]:
        return {name: getattr(self, name).numpy() for name in self.FIELDS}
