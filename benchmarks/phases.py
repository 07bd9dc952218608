"""What a particle of each phase costs (not a test): device memory per particle and CPU particle-steps/s of
3D runs of ice alone, water alone and ice on water, in float32 and float64, side by side in one invocation.

* ice alone: the floating plate (``floating-plate``, elastic ice on the buoyancy model) at two particles
  through its thickness;
* water alone: the 3D hydrostatic tank (``hydrostatic-tank-3d``: water at twice the walls' spacing, 20 mm),
  widened to 0.48 m x 0.48 m so that the walls are a smaller share;
* water alone with the ice's kernel: the same tank with the cubic B-spline at h = 1.3 dx (the tank's own is
  Wendland C2 at h = 2 dx, which a lattice of water at rest needs: docs/validation/water.md), so that the
  phase's cost shows apart from its kernel's reach;
* ice on water: the same tank with a floe 40 mm thick and 0.4 m wide (``setup.floe_thickness``), the ice at
  10 mm and the water at twice its spacing, the 3D default.

Each run is built by :class:`icesph.run.Simulation` from its case file, as ``icesph run`` builds it; every Warp
array of the model, the two states, the solver (neighbour list included) and the diagnostics is counted once
(:func:`icesph.memory.device_arrays`) and divided by the particle count (walls included, as particle-steps
count them). The timing takes ``--steps`` steps a round, the runs in turn, ``--rounds`` rounds, one thread
unless ICESPH_THREADS says otherwise, and reports the median.

    python benchmarks/phases.py                      # writes benchmarks/results/phases.{md,json}
    python benchmarks/phases.py --steps 20 --rounds 2 --out /tmp/phases
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

import numpy as np

TANK = ["water.tank_x=[0.0, 0.48]", "water.tank_y=[0.0, 0.48]"]
FLOE = TANK + ["setup.floe_thickness=0.04", "setup.floe_width=0.4",
        'material={model = "elastic", density = 900.0, youngs_modulus = 1.0e6, poisson_ratio = 0.3}']
RUNS = {
    "ice alone": ("floating-plate", ["numerics.spacing=0.02"]),
    "water alone": ("hydrostatic-tank-3d", TANK),
    "water alone, the ice's kernel": ("hydrostatic-tank-3d", TANK + ['water.kernel="cubic-spline"', "water.h_over_dx=1.3"]),
    "ice on water": ("hydrostatic-tank-3d", FLOE),
}
PRECISIONS = ("float32", "float64")


def build(case: str, overrides: list[str], precision: str):
    from icesph.config import load_case
    from icesph.run import Simulation

    return Simulation(load_case(case, overrides + [f'numerics.precision="{precision}"']))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--steps", type=int, default=40, help="steps a round")
    p.add_argument("--rounds", type=int, default=3, help="rounds, the runs in turn")
    p.add_argument("--out", help="output stem (default benchmarks/results/phases)")
    args = p.parse_args()
    os.environ.setdefault("ICESPH_THREADS", "1")
    from icesph._warp import init
    from icesph.memory import device_arrays

    init()
    sims, rows = {}, {}
    for label, (case, overrides) in RUNS.items():
        for precision in PRECISIONS:
            sim = build(case, overrides, precision)
            m = sim.model
            arrays = device_arrays({"model": m, "solver": sim.solver, "state": sim.state, "spare": sim.spare,
                                    "diagnostics": sim.diagnostics})
            n = m.particle_count
            water = n - m.body_end
            rows[(label, precision)] = {
                "case": case, "overrides": overrides, "precision": precision, "particles": n,
                "ice": m.solid_count, "water": water, "walls and bodies": m.body_end - m.solid_count,
                "bytes_per_particle": sum(arrays.values()) / n,
                "neighbor_table_bytes_per_particle": sum(v for k, v in arrays.items() if k.startswith("solver.neighbors")) / n,
                "neighbor_width": sim.solver.neighbors.max_neighbors,
                "neighbor_width_water": sim.solver.neighbors.water_max_neighbors}
            sim.advance(2)  # compile and warm up
            rows[(label, precision)]["mean_neighbors"] = float(np.mean(sim.solver.neighbors.count.numpy()))
            sims[(label, precision)] = sim
    rates = {key: [] for key in sims}
    for _ in range(args.rounds):  # in turn, so that a change in the machine's load hits all runs alike
        for key, sim in sims.items():
            t0 = time.perf_counter()
            sim.advance(args.steps)
            rates[key].append(rows[key]["particles"] * args.steps / (time.perf_counter() - t0))
    for key, sim in sims.items():
        rows[key]["particle_steps_per_second"] = float(np.median(rates[key]))
        rows[key]["rounds"] = rates[key]
        rows[key]["check"] = int(sim.solver.check())
        if rows[key]["check"]:
            # a figure measured on an overflowed neighbour list or a blown-up run is no figure
            raise SystemExit(f"{key[0]} ({key[1]}): the solver's check failed ({rows[key]['check']}: a negative "
                             "value is an overflowed neighbour list); nothing written")
    threads = os.environ.get("ICESPH_THREADS", "1")
    stem = Path(args.out) if args.out else Path(__file__).parent / "results" / "phases"
    stem.parent.mkdir(parents=True, exist_ok=True)
    Path(f"{stem}.json").write_text(json.dumps({"threads": threads, "steps": args.steps, "rounds": args.rounds,
                                                "rows": {f"{a} {b}": r for (a, b), r in rows.items()}}, indent=2) + "\n")
    cmd = f"python benchmarks/phases.py --steps {args.steps} --rounds {args.rounds}"
    lines = ["# What a particle of each phase costs: 3D, CPU", "",
             f"Written by `{cmd}` (ICESPH_THREADS={threads}): the runs of `benchmarks/phases.py`'s docstring, built "
             "from their case files; bytes of every device array per particle, and the median particle-steps/s of "
             f"{args.rounds} rounds of {args.steps} steps taking the runs in turn.", "",
             "| run | precision | particles (ice / water / walls) | B/particle | of which the neighbour list | list widths (ice and walls / water) | mean neighbours | particle-steps/s |",
             "|---|---|---|---|---|---|---|---|"]
    for (label, precision), r in rows.items():
        lines.append(f"| {label} | {precision} | {r['particles']} ({r['ice']} / {r['water']} / {r['walls and bodies']}) "
                     f"| {r['bytes_per_particle']:.0f} | {r['neighbor_table_bytes_per_particle']:.0f} | {r['neighbor_width']} / "
                     f"{r.get('neighbor_width_water', r['neighbor_width'])} "
                     f"| {r['mean_neighbors']:.0f} "
                     f"| {r['particle_steps_per_second']:.3g} |")
    for water in ("water alone", "water alone, the ice's kernel"):
        lines += ["", f"Per particle, {water} over ice alone: " + ", ".join(
            f"{p}: memory {rows[(water, p)]['bytes_per_particle'] / rows[('ice alone', p)]['bytes_per_particle']:.2f}, "
            f"time {rows[('ice alone', p)]['particle_steps_per_second'] / rows[(water, p)]['particle_steps_per_second']:.2f}"
            for p in PRECISIONS) + " (time: the inverse ratio of the rates; below 1, water costs less)."]
    lines += ["", "The neighbour table's rows have two widths, one for the ice and the walls and one for the water, each "
              "its phase's largest count at the start with a margin; where the water's kernel reaches farther than "
              "the ice's, a water row is the wider."]
    Path(f"{stem}.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
