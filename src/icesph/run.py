"""Run a case end to end: validate, build, step, record, plot, summarise.

The output folder holds ``case.toml`` (the case as run, every default filled in), ``timeseries.csv``,
``snapshots/*.h5`` with ``particles.xdmf``, ``summary.json`` and PNG plots. ``summary.json`` is written
when the run starts (status ``running``) and rewritten at the end (``completed``, ``unstable`` or
``interrupted``), always atomically.
"""

from __future__ import annotations

import math
import os
import signal
import sys
import threading
import time as _time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import warp as wp

from . import __version__
from ._warp import init, resolve_device
from .builder import ModelBuilder, TooManyParticles
from .cases.registry import case_module
from .config.loader import resolved_toml
from .diagnostics import Diagnostics
from .bodies import add_bodies
from .errors import CaseError, InstabilityError, OutputError, RunInterrupted
from .integration import Solver, SolverOptions
from .integration.multirate import time_steps
from .integration.solver import NeighborTableTooLarge
from .io.atomic import atomic_write_json, atomic_write_text
from .io.checkpoint import CHECKPOINT, read_checkpoint, write_checkpoint
from .io.plots import plot_run
from .water.tank import thin_ice_note
from .io.snapshots import SnapshotWriter
from .io.surfaces import SurfaceWriter
from .io.timeseries import TimeSeriesWriter, read_timeseries
from .materials import material_from_config
from .water import Water, submerged_fraction
from .water.buoyancy import up_axis
from .water.tank import add_water_tank, fluid_options

__all__ = ["Simulation", "RunResult", "RunInterrupted", "run_case", "prepare_output_dir"]

_RUN_MARKERS = ("summary.json", "case.toml", "timeseries.csv", CHECKPOINT)
# the first checkpoint comes after at most this much wall time [s], so that a run dying early loses little;
# then every time.checkpoint_wall_seconds
FIRST_CHECKPOINT_WALL_SECONDS = 60.0
#: without a terminal (a log file, a batch job), a plain progress line this often [s of wall time];
#: ICESPH_PROGRESS_SECONDS overrides it (0: at every output step)
PROGRESS_LOG_SECONDS = 300.0


def progress_log_seconds() -> float:
    """The wall time between plain progress lines: ``ICESPH_PROGRESS_SECONDS`` or :data:`PROGRESS_LOG_SECONDS`."""
    env = os.environ.get("ICESPH_PROGRESS_SECONDS")
    if env is None:
        return PROGRESS_LOG_SECONDS
    try:
        value = float(env)
    except ValueError:
        value = -1.0
    if not value >= 0.0:
        raise CaseError(f"ICESPH_PROGRESS_SECONDS = {env!r}: expected a number of seconds >= 0")
    return value


def progress_line(step: int, total: int, t: float, rate: float, particles: int) -> str:
    """``progress: step k/N (p%), t = ... s, ... particle-steps/s, about ... left``, the rate this invocation's."""
    left = (total - step) * particles / rate if rate > 0 else math.inf
    if math.isinf(left):
        eta = "time left unknown"
    elif left < 120.0:
        eta = f"about {left:.0f} s left"
    elif left < 7200.0:
        eta = f"about {left / 60:.0f} min left"
    else:
        eta = f"about {left / 3600:.1f} h left"
    return (f"progress: step {step}/{total} ({100.0 * step / max(total, 1):.1f}%), t = {t:.6g} s, "
            f"{rate:.3g} particle-steps/s, {eta}")


@dataclass
class RunResult:
    out_dir: Path
    summary: dict
    series: dict


def water_particles(cfg) -> bool:
    """Whether the case simulates its water as particles (``[water] model = "particles"``)."""
    return cfg.water is not None and cfg.water.model == "particles"


#: the [numerics] keys that are solver options of the same name
NUMERICS_OPTIONS = ("cfl", "viscosity_alpha", "viscosity_beta", "artificial_stress_epsilon", "artificial_stress_exponent",
                    "xsph_epsilon", "velocity_gradient", "kernel_correction", "neighbor_skin", "hourglass",
                    "contact_normal", "neighbor_search")


def solver_options(cfg) -> SolverOptions:
    n = cfg.numerics
    particles = water_particles(cfg)
    return SolverOptions(
        **{key: getattr(n, key) for key in NUMERICS_OPTIONS}, gravity=tuple(cfg.physics.gravity),
        max_neighbors=n.max_neighbors or None, water=None if particles else water_from_config(cfg.water),
        fluid=fluid_options(cfg.water) if particles else None,
    )


def water_from_config(w):
    """The :class:`~icesph.water.Water` (the buoyancy model) of a validated ``[water]`` table (None without
    one, or for water as particles)."""
    if w is None or w.model != "buoyancy":
        return None
    return Water(level=w.level, density=w.density, drag_linear=w.drag_linear, drag_quadratic=w.drag_quadratic,
                 current=tuple(w.current), dry_top=w.dry_top)


class Simulation:
    """A case built on a device: model, solver, the two states and the diagnostics."""

    def __init__(self, cfg, device: str = "cpu"):
        init()
        self.cfg = cfg
        self.device = resolve_device(device)
        self.case = case_module(cfg.setup.kind)
        self.model, velocity, self.build, self.tank = self._build(cfg, self.device)
        self.options = solver_options(cfg)
        fluid = self.options.fluid
        water_cfl, substeps = (fluid.cfl, fluid.ice_substeps) if fluid is not None else (0.25, 1)
        #: the step [s], and the ice's steps within it (:mod:`icesph.integration.multirate`; 1: one step for all)
        self.dt, self.substeps = time_steps(self.model, self.options.cfl, float(np.abs(velocity).max(initial=0.0)),
                                            water_cfl, substeps)
        if not (math.isfinite(self.dt) and self.dt > 0 and cfg.time.end_time / self.dt < 2**62):
            raise CaseError(f"the time step is {self.dt!r} s for an end time of {cfg.time.end_time!r} s: check "
                            f"material.youngs_modulus, material.density and numerics.spacing")
        try:
            self.solver = Solver(self.model, self.options, self.dt, self.substeps)
        except NeighborTableTooLarge as e:
            raise CaseError(
                f"numerics.neighbor_search = 'list': {e}; expected a table within half of that. Set "
                f"numerics.neighbor_search = 'cells' (no table: less than half the memory in 3D, the same "
                f"results), a smaller numerics.max_neighbors, or fewer particles"
            ) from None
        first = self.model.state(velocity)
        self.state = self.solver.prime(first, self.model.state(like=first))
        self.spare = first
        water = None
        if self.model.water is not None:
            water = {"impulse": self.solver.water_impulse, "speed": self.solver.water_speed,
                     "buoyancy": self._ice_buoyancy, "tank": self.tank}
        self.diagnostics = Diagnostics(self.model, self.build.probes, self.solver.body_impulse, self.build.monitors,
                                       self.build.force_zones, water=water)
        self.step_count = 0
        #: steps between updates of the dry-top mask (0: the case has none): a simulated time of the case,
        #: whatever the output interval
        self.dry_every = 0
        if self.build.dry_top is not None:
            self.dry_every = max(1, int(round(self.build.dry_top_interval / self.dt)))
            self.update_dry_top()

        #: whether the steps replay as CUDA graphs (on a GPU: :meth:`icesph.integration.Solver.capture`), and
        #: why not where a capture failed (the steps then launch kernel by kernel, with the same results)
        self.graphs, self.graph_error = False, ""
        if wp.get_device(self.device).is_cuda:
            try:
                self.graphs = self.solver.capture(self.state, self.spare)
            except Exception as e:  # noqa: BLE001 - a driver or Warp without graph capture: run without
                self.solver.drop_graphs()
                self.graph_error = f"{type(e).__name__}: {e}"

    @classmethod
    def model_of(cls, cfg, device: str = "cpu"):
        """The Model and solver options of ``cfg`` without a solver (what picks its kernels)."""
        init()
        model, _, _, _ = cls._build(cfg, resolve_device(device))
        return model, solver_options(cfg)

    @staticmethod
    def _build(cfg, device: str):
        """The case's Model on ``device``, its initial velocities, its CaseBuild and (water as particles) the
        water's layout (:func:`icesph.water.tank.add_water_tank`, else None). One-line CaseErrors."""
        material = material_from_config(cfg.material)
        builder = ModelBuilder(
            dim=cfg.case.dimension, spacing=cfg.numerics.spacing, h_over_dx=cfg.numerics.h_over_dx, material=material
        )
        case = case_module(cfg.setup.kind)
        tank = None
        try:
            build = case.build(cfg, builder)
            add_bodies(builder, cfg.bodies)
            if water_particles(cfg):
                tank = add_water_tank(cfg, builder, up_axis(cfg.physics.gravity)[1], laid=build.water,
                                      velocity=build.water_velocity)
        except TooManyParticles as e:
            raise CaseError(f"numerics.spacing = {cfg.numerics.spacing!r}: {e}") from None
        except (OverflowError, ZeroDivisionError, FloatingPointError) as e:
            raise CaseError(f"setup: the numbers of the [setup] and [material] tables are out of range for "
                            f"this case ({e})") from None
        solid = len(builder.solid_positions())
        if cfg.material is not None and solid < 2**cfg.case.dimension:
            raise CaseError(
                f"numerics.spacing = {cfg.numerics.spacing!r}: the solid gets only {solid} particle(s); expected a "
                f"spacing well below the size of the geometry"
            )
        names = [b.name for b in builder.bodies]
        if len(set(names)) != len(names):
            raise CaseError(f"bodies: the names {names!r} clash with the case's own bodies; choose others")
        try:
            model, velocity = builder.finalize(device=device, precision=cfg.numerics.precision)
        except ValueError as e:  # e.g. a body or load that selects no particle
            raise CaseError(str(e)) from None
        return model, velocity, build, tank

    @property
    def time(self) -> float:
        return self.step_count * self.dt

    def _ice_buoyancy(self, x: np.ndarray, rho: np.ndarray) -> np.ndarray:
        """What buoyancy alone (paper Eq. 11) would give the ice at positions ``x`` (ice particles' densities
        ``rho``): rho_w g times its volume below the still water's level, up [N] (3,) (per metre in 2D)."""
        w, m = self.cfg.water, self.model
        up, g = up_axis(self.cfg.physics.gravity)
        s = submerged_fraction(x @ up, w.level, m.spacing)
        volume = m.host["mass"][: m.solid_count] / rho
        return w.density * g * float(np.sum(s * volume)) * up

    def advance(self, steps: int) -> None:
        for _ in range(steps):
            self.solver.step(self.state, self.spare)
            self.state, self.spare = self.spare, self.state
            self.step_count += 1
            if self.dry_every and self.step_count % self.dry_every == 0:
                self.update_dry_top()

    def update_dry_top(self) -> None:
        """Set the solver's dry-top mask from the case's rule at the current state."""
        eps = self.state.particle_eps_p.numpy()[: self.model.solid_count]
        self.solver.set_dry_top(self.build.dry_top(eps))

    def checkpoint_arrays(self) -> dict:
        """Everything that carries over between steps (see :mod:`icesph.io.checkpoint`): the State, what the
        solver says it carries (:meth:`icesph.integration.Solver.carried`) and the diagnostics' totals."""
        out = {f"state_{k}": v for k, v in self.state.to_numpy().items()}
        out.update({name: arr.numpy() for name, arr in self.solver.carried().items()})
        out.update(self.diagnostics.carried())
        return out

    def checkpoint_meta(self) -> dict:
        return {"step": self.step_count, "dt": self.dt, "ice_substeps": self.substeps,
                "last_sample_time": self.diagnostics.last_sample_time,
                "particles": self.model.particle_count, "ice_impulse_since": self.diagnostics.impulse_since}

    def restore(self, arrays: dict, meta: dict) -> None:
        """Continue from a checkpoint of the same case (same particles and time step)."""
        if int(meta["particles"]) != self.model.particle_count or float(meta["dt"]) != self.dt:
            raise OutputError(
                f"the checkpoint does not belong to this case: {int(meta['particles'])} particles and "
                f"dt = {float(meta['dt'])!r} s, the case has {self.model.particle_count} and {self.dt!r} s"
            )
        if int(meta.get("ice_substeps", 1)) != self.substeps:  # the ice's steps within the water's
            raise OutputError(f"the checkpoint was written with the ice's {int(meta.get('ice_substeps', 1))} steps "
                              f"within each of the water's, the case takes {self.substeps} (water.ice_substeps)")
        carried = self.solver.carried()
        # an array that a checkpoint lacks is fine where this run holds one element only (nothing to restore)
        missing = sorted(k for k in set(carried) - set(arrays) if carried[k].size > 1)
        if missing:
            raise OutputError(f"the checkpoint lacks {', '.join(missing)}: it was written by an older icesph; "
                              f"run the case again instead of resuming it")
        carried = {k: v for k, v in carried.items() if k in arrays}
        for name, arr in carried.items():
            want = arr.numpy().shape
            if tuple(arrays[name].shape) != want:  # e.g. a neighbour table of another width
                raise OutputError(f"the checkpoint's {name} has the shape {tuple(arrays[name].shape)}, this icesph's "
                                  f"{want}: it was written by another icesph; run the case again")
        for name in self.state.FIELDS:
            getattr(self.state, name).assign(arrays[f"state_{name}"])
        for name, arr in carried.items():
            arr.assign(arrays[name])
        self.solver.neighbors.restored()
        self.step_count = int(meta["step"])
        self.diagnostics.last_sample_time = float(meta["last_sample_time"])
        self.diagnostics.restore(arrays, meta)

    def material_fields(self, arrays: dict) -> dict:
        """Per-particle material state for snapshots beyond stress and plastic strain (the cohesion)."""
        mat = self.model.material
        if hasattr(mat, "cohesion_at"):
            return {"cohesion": mat.cohesion_at(arrays["particle_eps_p"]).astype(np.float64)}
        return {}

    def load_fields(self) -> dict:
        """``ice_impulse`` for snapshots: the ice's impulse on each body particle since
        :attr:`Diagnostics.impulse_since` [N s] (n, 3), zero for the solid; empty for a case without bodies."""
        m, diag = self.model, self.diagnostics
        out = {}
        if m.bodies and diag.body_impulse is not None:
            ice = np.zeros((m.body_end, 3))
            ice[m.solid_count:] = diag.impulse_total
            out["ice_impulse"] = ice
        if diag.water_impulse_total is not None:
            out["water_impulse"] = diag.water_impulse_total.copy()
        return out

    def instability_message(self, code: int) -> str:
        x = self.state.particle_x.numpy()
        m = self.model
        if code > 0 and code - 1 >= m.body_end:
            v_all = self.state.particle_v.numpy()[m.body_end:]
            speed = np.linalg.norm(v_all, axis=1)
            bad = np.nonzero(~np.isfinite(speed))[0]
            k = int(bad[0]) if len(bad) else int(np.argmax(speed))
            i, v = m.body_end + k, v_all[k]
            return (
                f"run went unstable at step {self.step_count} (t = {self.time:.6g} s): water particle {i} at "
                f"x = ({x[i][0]:.6g}, {x[i][1]:.6g}, {x[i][2]:.6g}) m has velocity "
                f"({v[0]:.3g}, {v[1]:.3g}, {v[2]:.3g}) m/s (limit: the water's sound speed "
                f"{m.water.material.sound_speed:.4g} m/s). Try a smaller water.cfl, more water.viscosity_alpha or "
                f"a larger water.sound_speed."
            )
        if code > 0:
            v_all = self.state.particle_v.numpy()[: self.model.solid_count]
            speed = np.linalg.norm(v_all, axis=1)
            bad = np.nonzero(~np.isfinite(speed))[0]
            i = int(bad[0]) if len(bad) else int(np.argmax(speed))
            v = v_all[i]
            return (
                f"run went unstable at step {self.step_count} (t = {self.time:.6g} s): particle {i} at "
                f"x = ({x[i][0]:.6g}, {x[i][1]:.6g}, {x[i][2]:.6g}) m has velocity "
                f"({v[0]:.3g}, {v[1]:.3g}, {v[2]:.3g}) m/s (limit: the P-wave speed "
                f"{self.model.material.p_wave_speed:.4g} m/s). Try a smaller numerics.cfl or more viscosity."
            )
        i = -code - 1
        nb = self.solver.neighbors
        water = i >= self.model.body_end
        return (
            f"neighbour list overflow at step {self.step_count} (t = {self.time:.6g} s): "
            f"{'water particle' if water else 'particle'} {i} at "
            f"x = ({x[i][0]:.6g}, {x[i][1]:.6g}, {x[i][2]:.6g}) m has more than "
            f"{nb.water_max_neighbors if water else nb.max_neighbors} neighbours within "
            f"{'2 h_w' if water else '2h'}: the particles have clumped (a wider list: numerics.max_neighbors)."
        )


def prepare_output_dir(out_dir: Path, overwrite: bool) -> None:
    """Create ``out_dir``; refuse one holding another run unless ``overwrite``; check it is writable."""
    if out_dir.exists() and not out_dir.is_dir():
        raise OutputError(f"output folder {out_dir} exists and is not a folder")
    if out_dir.is_dir() and any((out_dir / m).exists() for m in _RUN_MARKERS):
        if not overwrite:
            raise OutputError(
                f"output folder {out_dir} already holds a run; pass --overwrite to replace it or --out to choose another"
            )
        for name in (*_RUN_MARKERS, "particles.xdmf", "bodies.xdmf"):
            (out_dir / name).unlink(missing_ok=True)
        for folder, pattern in (("snapshots", "snap_*.h5"), ("surfaces", "surf_*.h5")):
            if (out_dir / folder).is_dir():
                for f in (out_dir / folder).glob(pattern):
                    f.unlink()
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        probe = out_dir / f".write-test-{os.getpid()}"
        probe.write_bytes(b"x")
        probe.unlink()
    except OSError as e:
        raise OutputError(f"output folder {out_dir} is not writable: {e.strerror or e}") from None


def _progress(total_steps: int, enabled: bool):
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    return Progress(
        TextColumn("[bold]t = {task.fields[t]:.4g} s"),
        BarColumn(),
        TextColumn("step {task.completed:.0f}/{task.total:.0f}"),
        TextColumn("{task.fields[rate]:.3g} particle-steps/s"),
        TimeRemainingColumn(),
        disable=not enabled,
        transient=False,
    )


def _truncate_timeseries(path: Path, last_step: int, columns: list[str]) -> list[str]:
    """Keep the header and the complete rows up to ``last_step``: the rows a killed run wrote after its
    last checkpoint will be written again by the resumed run. Where this run's ``columns`` extend the file's
    at the end (a newer icesph records more), the kept rows get nan in the new columns; returns those."""
    text = path.read_text()
    lines = text.split("\n")
    complete = lines[:-1]  # the last element is "" after a final newline, or a partial row
    header, rows = complete[0], complete[1:]
    names = header.split(",")
    step_col = names.index("step")
    kept = [r for r in rows if r and int(r.split(",")[step_col]) <= last_step]
    added = []
    if len(columns) > len(names) and columns[: len(names)] == names:
        added = columns[len(names):]
        header = ",".join(columns)
        kept = [r + ",nan" * len(added) for r in kept]
    atomic_write_text(path, "\n".join([header] + kept) + "\n")
    return added


class _Signals:
    """Turn Ctrl-C and SIGTERM into a flag the run loop checks between chunks of steps."""

    def __init__(self):
        self.caught: str | None = None
        self._old = {}

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._old[sig] = signal.signal(sig, self._handle)
        return self

    def _handle(self, signum, frame):
        self.caught = signal.Signals(signum).name

    def __exit__(self, *exc):
        for sig, handler in self._old.items():
            signal.signal(sig, handler)
        return False


def run_case(cfg, out_dir: str | Path, *, device: str = "cpu", overwrite: bool = False,
             progress: bool | None = None, plots: bool = True, log=print, resume: bool = False) -> RunResult:
    """Run ``cfg`` into ``out_dir``, or with ``resume`` continue the run there from its checkpoint.

    A run stopped before its first checkpoint (the folder holds its case.toml, no checkpoint) is started
    again from the beginning, which ``log`` says in one line.

    Raises OutputError before any work if the folder cannot be used (or, when resuming, holds no run),
    InstabilityError (after writing everything so far and a last snapshot) if the run blows up, and
    RunInterrupted after Ctrl-C or SIGTERM, once a checkpoint is written."""
    report_gap = progress_log_seconds()  # a bad ICESPH_PROGRESS_SECONDS stops here, before any work
    out_dir = Path(out_dir)
    if resume and not (out_dir / CHECKPOINT).is_file():
        if not (out_dir / "case.toml").is_file():
            raise OutputError(f"{out_dir} holds no {CHECKPOINT} and no case.toml: no run was started there")
        log(f"{out_dir} holds no {CHECKPOINT} (the run stopped before its first): starting it again from the "
            f"beginning")
        prepare_output_dir(out_dir, overwrite=True)
        atomic_write_text(out_dir / "case.toml", resolved_toml(cfg))  # so that a kill from here on can resume
        resume = False
    elif resume:
        ckpt_arrays, ckpt_meta = read_checkpoint(out_dir / CHECKPOINT)
    else:
        prepare_output_dir(out_dir, overwrite)
    sim = Simulation(cfg, device)
    model, dt = sim.model, sim.dt
    t_cfg = cfg.time
    total = int(math.ceil(t_cfg.end_time / dt - 1e-9))
    out_every = max(1, int(round(t_cfg.output_interval / dt)))
    snap_every = max(out_every, int(round(t_cfg.snapshot_interval / dt / out_every)) * out_every)
    check_every = max(1, min(t_cfg.check_interval_steps, out_every))
    ckpt_every = t_cfg.checkpoint_interval_steps

    summary = {
        "status": "running", "case": cfg.case.name, "icesph_version": __version__, "device": sim.device,
        "precision": cfg.numerics.precision, "particles": model.particle_count,
        "solid_particles": model.solid_count, "dt": dt, "ice_substeps": sim.substeps, "steps": 0,
        "end_time": t_cfg.end_time,
    }
    columns = ["time", "step", "dt"] + sim.diagnostics.columns()
    nb = model.body_end
    snaps = SnapshotWriter(out_dir, model.host["x0"][:nb], model.host["body"][:nb], [b.name for b in model.bodies],
                           water=model.water.material.pressure if model.water is not None else None)
    surfaces = SurfaceWriter(out_dir, model.host.get("surfaces", {}))
    try:
        if resume:
            sim.restore(ckpt_arrays, ckpt_meta)
            atomic_write_text(out_dir / "case.toml", resolved_toml(cfg))  # e.g. a new end time
            added = _truncate_timeseries(out_dir / "timeseries.csv", sim.step_count, columns)
            if added:
                log(f"timeseries.csv: the columns {', '.join(added)} are new in this version of icesph; "
                    f"nan in the rows before step {sim.step_count}")
            snaps.adopt_existing(sim.step_count)
            surfaces.adopt_existing(sim.step_count)
            summary["resumed_from_step"] = sim.step_count
        else:
            atomic_write_text(out_dir / "case.toml", resolved_toml(cfg))
        atomic_write_json(out_dir / "summary.json", summary)
        ts = TimeSeriesWriter(out_dir / "timeseries.csv", columns, append=resume)
    except OSError as e:
        raise OutputError(f"cannot write to {out_dir}: {e.strerror or e}") from None

    def record(snapshot: bool):
        row = {"time": sim.time, "step": sim.step_count, "dt": dt, **sim.diagnostics.sample(sim.state, sim.time)}
        ts.write(row)
        if snapshot:
            arrays = sim.state.to_numpy()
            snaps.write(sim.step_count, sim.time, arrays, sim.material_fields(arrays) | sim.load_fields(),
                        {"ice_impulse_since": sim.diagnostics.impulse_since})
            surfaces.write(sim.step_count, sim.time)

    def checkpoint():
        write_checkpoint(out_dir, sim.checkpoint_arrays(), sim.checkpoint_meta())

    if progress is None:
        progress = sys.stderr.isatty()
    report_gap = None if progress else report_gap
    verb = f"resuming at step {sim.step_count} (t = {sim.time:.6g} s)" if resume else "starting"
    within = f" (the ice's {sim.substeps} steps within each)" if sim.substeps > 1 else ""
    log(f"icesph {__version__}: case {cfg.case.name!r}, {model.particle_count} particles "
        f"({model.solid_count} solid), dt = {dt:.4g} s{within}, {total} steps, device {sim.device}; {verb}")
    thin = thin_ice_note(model, cfg.physics.gravity)
    if thin:
        log(thin)
    if sim.graph_error:
        log(f"the step could not be captured as a CUDA graph ({sim.graph_error}); it launches kernel by kernel")
    wall0 = _time.perf_counter()
    start_step = sim.step_count
    last_ckpt_step, last_ckpt_wall = sim.step_count, wall0
    last_report = wall0
    ckpt_wall_gap = min(FIRST_CHECKPOINT_WALL_SECONDS, t_cfg.checkpoint_wall_seconds)  # early, then the schedule
    status = "completed"
    try:
        with _Signals() as signals, _progress(total, progress) as bar:
            if not resume:
                record(snapshot=True)
            task = bar.add_task("run", total=total, t=sim.time, rate=0.0, completed=sim.step_count)
            while sim.step_count < total:
                k = sim.step_count
                n = min(check_every - k % check_every, out_every - k % out_every, total - k)
                sim.advance(n)
                code = sim.solver.check()
                if code:
                    status = "unstable"
                    arrays = sim.state.to_numpy()
                    snaps.write(sim.step_count, sim.time, arrays, sim.material_fields(arrays) | sim.load_fields())
                    raise InstabilityError(
                        sim.instability_message(code)
                        + f" Everything up to here is kept in {out_dir}; the last snapshot holds the bad state."
                    )
                if sim.step_count % out_every == 0 or sim.step_count == total:
                    record(snapshot=sim.step_count % snap_every == 0 or sim.step_count == total)
                    now = _time.perf_counter()
                    if sim.step_count < total and (
                        (ckpt_every and sim.step_count - last_ckpt_step >= ckpt_every)
                        or now - last_ckpt_wall >= ckpt_wall_gap
                    ):
                        checkpoint()
                        last_ckpt_step, last_ckpt_wall = sim.step_count, now
                        ckpt_wall_gap = t_cfg.checkpoint_wall_seconds
                if signals.caught and sim.step_count < total:
                    checkpoint()
                    status = "interrupted"
                    raise RunInterrupted(
                        f"{signals.caught} at step {sim.step_count} (t = {sim.time:.6g} s): checkpoint written; "
                        f"resume with: icesph run --resume {out_dir}"
                    )
                now = _time.perf_counter()
                rate = model.particle_count * (sim.step_count - start_step) / max(now - wall0, 1e-9)
                bar.update(task, completed=sim.step_count, t=sim.time, rate=rate)
                if report_gap is not None and now - last_report >= report_gap and sim.step_count < total:
                    log(progress_line(sim.step_count, total, sim.time, rate, model.particle_count))
                    last_report = now
            checkpoint()  # the end state: `--resume DIR --end-time T` extends a finished run
    except OSError as e:
        status = "failed"
        raise OutputError(
            f"writing the output in {out_dir} failed at step {sim.step_count} (t = {sim.time:.6g} s): "
            f"{e.strerror or e}. What was written before is intact; the last checkpoint (if any) can be resumed."
        ) from None
    finally:
        wall = _time.perf_counter() - wall0
        ts.close()
        # wall_seconds and the rate are this invocation's: a resumed run ran from first_step
        summary.update(
            status=status, steps=sim.step_count, first_step=start_step, simulated_time=sim.time, wall_seconds=wall,
            particle_steps_per_second=model.particle_count * (sim.step_count - start_step) / max(wall, 1e-9),
        )
        try:
            atomic_write_json(out_dir / "summary.json", summary)
        except OSError:
            pass  # the disk is full: the error being raised says so
    series = read_timeseries(out_dir / "timeseries.csv")
    if plots:
        plot_run(out_dir, series, sim.build.probes, sim.build.reference, sim.build.reference_label)
        if hasattr(sim.case, "postprocess"):
            sim.case.postprocess(out_dir, series, cfg)
    ran = f"{sim.step_count} steps" if start_step == 0 else \
        f"{sim.step_count} steps, {sim.step_count - start_step} of them from the resume at step {start_step},"
    log(f"done: {ran} in {wall:.1f} s ({summary['particle_steps_per_second']:.3g} particle-steps/s); "
        f"output in {out_dir}")
    return RunResult(out_dir, summary, series)
