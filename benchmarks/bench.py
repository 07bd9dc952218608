"""Throughput benchmark (not a test): particle-steps per second and wall time on one device.

* the oscillating plate at PySPH's resolution (dx = 0.002 m), run for ``--plate-time`` simulated seconds
  through the same path as ``icesph run`` (outputs included);
* a 3D elastic block of about 1e4, 1e5 and 1e6 particles (free, in a shear mode), timed over a fixed
  number of steps after a warm-up step (compilation excluded).

Writes a JSON and a Markdown table to ``--out`` (default benchmarks/results/<device>.{json,md}).

    python benchmarks/bench.py --device cpu
    python benchmarks/bench.py --device cuda --precision float32 --sizes 1e4 1e5 1e6 4e6
"""

from __future__ import annotations

import argparse
import json
import platform
import tempfile
import time
from pathlib import Path

import numpy as np
import warp as wp

from icesph import __version__
from icesph._warp import init, resolve_device
from icesph.builder import ModelBuilder, lattice_box
from icesph.integration import Solver, SolverOptions, stable_time_step
from icesph.integration.launcher import cpu_threads
from icesph.materials import LinearElastic


def plate(device: str, sim_time: float, cfl: float | None = None) -> dict:
    from icesph.config import load_case
    from icesph.run import run_case

    sets = [f"time.end_time={sim_time}", "time.snapshot_interval=0.25"] + ([] if cfl is None else [f"numerics.cfl={cfl}"])
    cfg = load_case("oscillating-plate", sets)
    with tempfile.TemporaryDirectory() as tmp:
        res = run_case(cfg, Path(tmp) / "plate", device=device, progress=False, plots=False, log=lambda *a: None)
    s = res.summary
    return {
        "case": "oscillating-plate dx=0.002", "particles": s["particles"], "steps": s["steps"],
        "cfl": cfg.numerics.cfl, "dt_s": s["dt"],
        "simulated_time_s": s["simulated_time"], "wall_s": s["wall_seconds"],
        "wall_per_simulated_second_s": s["wall_seconds"] / s["simulated_time"],
        "particle_steps_per_second": s["particle_steps_per_second"],
    }


def block(device: str, target: float, precision: str, steps: int | None) -> dict:
    mat = LinearElastic(density=917.0, youngs_modulus=1.0e9, poisson_ratio=0.3)
    side = int(round(target ** (1.0 / 3.0)))
    dx = 1.0 / side
    b = ModelBuilder(dim=3, spacing=dx, h_over_dx=1.3, material=mat)
    x = lattice_box([0, 0, 0], [1, 1, 1], dx, 3)
    v = np.zeros_like(x)
    v[:, 0] = 0.01 * np.sin(np.pi * x[:, 1])
    b.add_solid(x, v)
    model, v0 = b.finalize(device=device, precision=precision)
    opts = SolverOptions()
    dt = stable_time_step(model, opts.cfl)
    solver = Solver(model, opts, dt)
    s0 = model.state(v0)
    s = solver.prime(s0, model.state())
    o = s0
    solver.step(s, o)
    s, o = o, s
    captured = solver.capture(s, o)
    solver.step(s, o)
    s, o = o, s
    wp.synchronize_device(device)
    n = model.particle_count
    if steps is None:
        steps = max(5, min(200, int(3e7 / n)))
    t0 = time.perf_counter()
    for _ in range(steps):
        solver.step(s, o)
        s, o = o, s
    wp.synchronize_device(device)
    wall = time.perf_counter() - t0
    return {
        "case": f"3D elastic block {side}^3", "particles": n, "steps": steps, "wall_s": wall,
        "particle_steps_per_second": n * steps / wall, "cuda_graph": captured, "precision": precision,
        "check": solver.check(),
    }


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", default="cpu")
    p.add_argument("--precision", default="float64", choices=["float64", "float32"])
    p.add_argument("--sizes", nargs="*", type=float, default=[1e4, 1e5, 1e6])
    p.add_argument("--plate-time", type=float, default=1.0, help="simulated seconds of the plate (0: skip)")
    p.add_argument("--plate-repeat", type=int, default=3,
                   help="plate runs; the table gives the median and the range (a shared machine is noisy)")
    p.add_argument("--plate-cfl", type=float, help="the plate's numerics.cfl (default: the case file's)")
    p.add_argument("--steps", type=int, help="steps per block size (default: from the size)")
    p.add_argument("--out", help="output stem (default benchmarks/results/<device>)")
    args = p.parse_args()
    init()
    device = resolve_device(args.device)
    rows = []
    plate_walls = []
    if args.plate_time > 0:
        runs = []
        for _ in range(max(1, args.plate_repeat)):
            runs.append(plate(device, args.plate_time, args.plate_cfl))
            print(runs[-1], flush=True)
        runs.sort(key=lambda r: r["wall_s"])
        plate_walls = [r["wall_per_simulated_second_s"] for r in runs]
        rows.append(dict(runs[len(runs) // 2], runs=len(runs), wall_per_simulated_second_all_s=plate_walls))
    for size in args.sizes:
        rows.append(block(device, size, args.precision, args.steps))
        print(rows[-1], flush=True)
    meta = {"icesph_version": __version__, "warp_version": wp.config.version, "device": device,
            "device_name": wp.get_device(device).name, "machine": platform.processor() or platform.machine(),
            "cpu_threads_for_launches": cpu_threads()}
    stem = Path(args.out) if args.out else Path(__file__).parent / "results" / device.replace(":", "")
    stem.parent.mkdir(parents=True, exist_ok=True)
    Path(f"{stem}.json").write_text(json.dumps({"meta": meta, "rows": rows}, indent=2) + "\n")
    lines = [f"Benchmark on {meta['device_name']} ({device}), icesph {__version__}, warp {meta['warp_version']}", "",
             "| case | particles | steps | wall [s] | particle-steps/s |", "|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['case']} | {r['particles']} | {r['steps']} | {r['wall_s']:.2f} | {r['particle_steps_per_second']:.3g} |")
    if args.plate_time > 0:
        r0 = rows[0]
        lines += ["", f"Plate (cfl = {r0['cfl']:g}, dt = {r0['dt_s']:.4g} s): {r0['wall_per_simulated_second_s']:.1f} s of "
                  f"wall time per simulated second, the median of {len(plate_walls)} runs (range "
                  f"{min(plate_walls):.1f} to {max(plate_walls):.1f} s); PySPH 1.0b2 needs about 670 s on this "
                  f"machine kind (shared/notes), {670.0 / r0['wall_per_simulated_second_s']:.1f} times as long."]
    Path(f"{stem}.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
