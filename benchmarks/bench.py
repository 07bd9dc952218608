"""Throughput benchmark (not a test): particle-steps per second and wall time on one device.

* the oscillating plate at PySPH's resolution (dx = 0.002 m), run for ``--plate-time`` simulated seconds
  through the same path as ``icesph run`` (outputs included);
* a 3D elastic block of about 1e4, 1e5 and 1e6 particles (free, in a shear mode), timed over a fixed
  number of steps after a warm-up step (compilation excluded); ``--dims 2 3`` adds 2D blocks. Beside
  particle-steps/s, pair interactions/s: particle-steps/s times the mean number of neighbours within the
  support 2h (a figure that compares 2D with 3D and one code with another);
* with ``--peers``: PySPH's oscillating plate (../shared/peers/pysph_plate.sh: PySPH 1.0b2, the same plate at
  dx = 0.002 m) and icesph's, run alternately in this one invocation on the same threads, over the same
  simulated time (``--peers-time``); the ratio of their wall times per simulated second is from this run
  alone. Each side's time is its time-stepping loop (PySPH: ``solve()`` with output off after a warm-up run
  that compiles its code; icesph: ``run_case``'s loop, its outputs included).

Writes a JSON and a Markdown table to ``--out`` (default benchmarks/results/<device>.{json,md}).

    python benchmarks/bench.py --device cpu
    python benchmarks/bench.py --peers --plate-time 0 --sizes      # PySPH side by side only
    python benchmarks/bench.py --device cuda --precision float32 --sizes 1e4 1e5 1e6 4e6
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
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


PYSPH_SCRIPT = Path(__file__).resolve().parents[1].parent / "shared" / "peers" / "pysph_plate.sh"


def pysph_plate(script: Path, sim_time: float, threads: int, venv: str | None) -> dict:
    """One timed run of PySPH's plate; the script's last line is ``PYSPH key=value ...``."""
    env = dict(os.environ, TF=str(sim_time), THREADS=str(threads))
    if venv:
        env["PYSPH_VENV"] = venv
    out = subprocess.run(["bash", str(script)], env=env, capture_output=True, text=True)
    line = next((ln for ln in reversed(out.stdout.splitlines()) if ln.startswith("PYSPH ")), None)
    if out.returncode != 0 or line is None:
        raise SystemExit(f"{script} failed (exit {out.returncode}): {(out.stderr or out.stdout)[-2000:]}")
    kv = dict(item.split("=", 1) for item in line.split()[1:])
    return {"case": "PySPH 1.0b2 oscillating plate dx=0.002", "particles": int(kv["particles"]),
            "steps": int(kv["steps"]), "simulated_time_s": float(kv["sim_time"]), "wall_s": float(kv["run_s"]),
            "wall_per_simulated_second_s": float(kv["wall_per_sim_s"]), "particle_steps_per_second": float(kv["pps"]),
            "threads": int(kv.get("threads", threads))}


def peers(device: str, sim_time: float, rounds: int, script: Path, venv: str | None) -> dict:
    """PySPH's plate and icesph's, alternately, ``rounds`` times each; medians and their ratio."""
    threads = cpu_threads()
    ours, theirs = [], []
    for _ in range(rounds):
        theirs.append(pysph_plate(script, sim_time, threads, venv))
        print(theirs[-1], flush=True)
        ours.append(plate(device, sim_time))
        print(ours[-1], flush=True)
    med = lambda rows: float(np.median([r["wall_per_simulated_second_s"] for r in rows]))  # noqa: E731
    return {"simulated_time_s": sim_time, "rounds": rounds, "threads": threads, "pysph": theirs, "icesph": ours,
            "pysph_wall_per_simulated_second_s": med(theirs), "icesph_wall_per_simulated_second_s": med(ours),
            "ratio": med(theirs) / med(ours)}


def mean_support_neighbours(solver, x: np.ndarray, sample: int = 20000) -> float:
    """Mean number of listed neighbours within the support 2h, over (a sample of) the particles; with the cell
    walk (no list), the particles within 2h but the particle itself, from a k-d tree."""
    idx = np.linspace(0, len(x) - 1, min(sample, len(x))).astype(int)
    two_h = 2.0 * solver.model.smoothing_length
    if solver.neighbors.search != "list":
        from scipy.spatial import cKDTree

        inside = cKDTree(x).query_ball_point(x[idx], np.nextafter(two_h, 0.0), return_length=True)
        return float(np.mean(inside - 1))
    count = solver.neighbors.count.numpy()
    index = solver.neighbors.rows()
    total = 0
    for i in idx:
        nb = index[i, : count[i]]
        total += int(np.sum(np.sum((x[nb] - x[i]) ** 2, axis=1) < two_h * two_h))
    return total / len(idx)


def block(device: str, target: float, precision: str, steps: int | None, dim: int = 3,
          search: str = "list") -> dict:
    mat = LinearElastic(density=917.0, youngs_modulus=1.0e9, poisson_ratio=0.3)
    side = int(round(target ** (1.0 / dim)))
    dx = 1.0 / side
    b = ModelBuilder(dim=dim, spacing=dx, h_over_dx=1.3, material=mat)
    x = lattice_box([0, 0, 0], [1, 1, 1], dx, dim)
    v = np.zeros_like(x)
    v[:, 0] = 0.01 * np.sin(np.pi * x[:, 1])
    b.add_solid(x, v)
    model, v0 = b.finalize(device=device, precision=precision)
    opts = SolverOptions(neighbor_search=search)
    dt = stable_time_step(model, opts.cfl)
    solver = Solver(model, opts, dt)
    s0 = model.state(v0)
    s = solver.prime(s0, model.state(like=s0))
    o = s0
    solver.step(s, o)
    s, o = o, s
    captured = solver.capture(s, o)
    solver.step(s, o)
    s, o = o, s
    wp.synchronize_device(device)
    n = model.particle_count
    if steps is None:
        steps = max(5, min(200, int((3e7 if dim == 3 else 1e8) / n)))
    t0 = time.perf_counter()
    for _ in range(steps):
        solver.step(s, o)
        s, o = o, s
    wp.synchronize_device(device)
    wall = time.perf_counter() - t0
    neighbours = mean_support_neighbours(solver, s.particle_x.numpy())
    return {
        "case": f"{dim}D elastic block {side}^{dim}", "particles": n, "steps": steps, "wall_s": wall,
        "particle_steps_per_second": n * steps / wall, "cuda_graph": captured, "precision": precision, "search": search,
        "neighbours_within_2h": neighbours, "pair_interactions_per_second": n * steps / wall * neighbours,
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
    p.add_argument("--dims", nargs="*", type=int, default=[3], help="dimensions of the blocks")
    p.add_argument("--search", default="list", choices=["list", "cells"],
                   help="the blocks' neighbour search (numerics.neighbor_search)")
    p.add_argument("--peers", action="store_true", help="also run PySPH's plate and icesph's side by side")
    p.add_argument("--peers-time", type=float, default=0.02, help="simulated seconds of each side-by-side run")
    p.add_argument("--peers-rounds", type=int, default=2, help="side-by-side runs of each code, alternating")
    p.add_argument("--pysph-script", default=str(PYSPH_SCRIPT))
    p.add_argument("--pysph-venv", help="PySPH's virtual environment (default: the script's)")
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
    for dim in args.dims:
        for size in args.sizes:
            rows.append(block(device, size, args.precision, args.steps, dim, args.search))
            print(rows[-1], flush=True)
    side_by_side = None
    if args.peers:
        side_by_side = peers(device, args.peers_time, max(1, args.peers_rounds), Path(args.pysph_script),
                             args.pysph_venv)
    meta = {"icesph_version": __version__, "warp_version": wp.config.version, "device": device,
            "device_name": wp.get_device(device).name, "machine": platform.processor() or platform.machine(),
            "cpu_threads_for_launches": cpu_threads(),
            "load_average": [round(x, 2) for x in os.getloadavg()]}
    stem = Path(args.out) if args.out else Path(__file__).parent / "results" / device.replace(":", "")
    stem.parent.mkdir(parents=True, exist_ok=True)
    if rows:  # a peers-only run (--plate-time 0 --sizes) leaves the device's results as they are
        Path(f"{stem}.json").write_text(json.dumps({"meta": meta, "rows": rows, "peers": side_by_side}, indent=2)
                                        + "\n")
    lines = [f"Benchmark on {meta['device_name']} ({device}), icesph {__version__}, warp {meta['warp_version']}, "
             f"{meta['cpu_threads_for_launches']} thread(s) for CPU launches, load average at the end "
             f"{' '.join(map(str, meta['load_average']))}", "",
             "| case | particles | steps | wall [s] | particle-steps/s | neighbours within 2h | pair interactions/s |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        nb = r.get("neighbours_within_2h")
        lines.append(f"| {r['case']} | {r['particles']} | {r['steps']} | {r['wall_s']:.2f} | "
                     f"{r['particle_steps_per_second']:.3g} | {'' if nb is None else f'{nb:.1f}'} | "
                     f"{'' if nb is None else format(r['pair_interactions_per_second'], '.3g')} |")
    if side_by_side:
        sb = side_by_side
        lines += ["", f"Side by side in this run ({sb['rounds']} alternating runs of each, {sb['simulated_time_s']:g} "
                  f"simulated seconds each, {sb['threads']} thread(s) each, load average at the end "
                  f"{' '.join(map(str, meta['load_average']))}): PySPH 1.0b2 "
                  f"{sb['pysph_wall_per_simulated_second_s']:.1f} s of wall time per simulated second, icesph "
                  f"{sb['icesph_wall_per_simulated_second_s']:.1f} s (medians): icesph is **{sb['ratio']:.1f} times** "
                  "as fast.", "", "| run | code | particles | steps | wall [s] | wall per simulated second [s] | "
                  "particle-steps/s |", "|---|---|---|---|---|---|---|"]
        for k, (a, b) in enumerate(zip(sb["pysph"], sb["icesph"])):
            for code, r in (("PySPH", a), ("icesph", b)):
                lines.append(f"| {k + 1} | {code} | {r['particles']} | {r['steps']} | {r['wall_s']:.2f} | "
                             f"{r['wall_per_simulated_second_s']:.1f} | {r['particle_steps_per_second']:.3g} |")
    if args.plate_time > 0:
        r0 = rows[0]
        lines += ["", f"Plate (cfl = {r0['cfl']:g}, dt = {r0['dt_s']:.4g} s): {r0['wall_per_simulated_second_s']:.1f} s of "
                  f"wall time per simulated second, the median of {len(plate_walls)} runs (range "
                  f"{min(plate_walls):.1f} to {max(plate_walls):.1f} s). The ratio to PySPH: `--peers`, measured "
                  "side by side (benchmarks/results/peers.md)."]
    if rows:
        Path(f"{stem}.md").write_text("\n".join(lines) + "\n")
    if side_by_side:
        at = next(k for k, ln in enumerate(lines) if ln.startswith("Side by side"))
        end = next((k for k in range(at + 1, len(lines)) if lines[k].startswith("Plate (")), len(lines))
        head = [f"# icesph and PySPH side by side: the oscillating plate (dx = 0.002 m), {meta['device_name']}", "",
                f"Written by `python benchmarks/bench.py {' '.join(sys.argv[1:])}` (this file: the side-by-side part "
                "of its run).", ""]
        (stem.parent / "peers.md").write_text("\n".join(head + lines[at:end]).rstrip() + "\n")
        (stem.parent / "peers.json").write_text(json.dumps({"meta": meta, "peers": side_by_side}, indent=2) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
