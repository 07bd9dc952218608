"""Throughput and memory of the 3D floating plate (not a test): the shipped case (four particles through the
ice, hourglass control, water with the dry top) with its sheet's radius set for about 1e5 and 1e6
particles, on the CPU with the threads the machine allows. Reports particle-steps/s over ``--steps`` steps
after a warm-up, and the bytes per particle of every device array the run holds (model, both states,
solver with its neighbour list, diagnostics), as :mod:`icesph.memory` counts them.

    python benchmarks/floating_plate.py                    # writes benchmarks/results/floating_plate.{md,json}
    python benchmarks/floating_plate.py --sizes 1e5 --steps 10 --out /tmp/fp
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

RESULTS = Path(__file__).resolve().parent / "results"


def measure(size: float, steps: int, precision: str, device: str) -> dict:
    from icesph.config import load_case
    from icesph.memory import device_bytes
    from icesph.run import Simulation

    base = load_case("floating-plate")
    dx, layers = base.numerics.spacing, round(base.setup.thickness / base.numerics.spacing)
    radius = math.sqrt(size * dx * dx / (layers * math.pi))
    cfg = load_case("floating-plate", [f"setup.sheet_radius={radius!r}", f'numerics.precision="{precision}"'])
    sim = Simulation(cfg, device)
    sim.advance(3)  # compile and warm up
    t0 = time.perf_counter()
    sim.advance(steps)
    sim.solver.check()
    wall = time.perf_counter() - t0
    n = sim.model.particle_count
    total = device_bytes({"model": sim.model, "solver": sim.solver, "state": sim.state, "spare": sim.spare,
                          "diagnostics": sim.diagnostics})
    return {"particles": n, "sheet_radius": radius, "precision": precision, "steps": steps, "wall_seconds": wall,
            "particle_steps_per_second": n * steps / wall, "bytes_per_particle": total / n}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python benchmarks/floating_plate.py")
    p.add_argument("--sizes", nargs="*", type=float, default=[1e5, 1e6])
    p.add_argument("--steps", type=int, default=20)
    p.add_argument("--precisions", nargs="*", default=["float64", "float32"])
    p.add_argument("--device", default="cpu")
    p.add_argument("--out", default=str(RESULTS / "floating_plate"))
    args = p.parse_args(argv)
    import os

    rows = [measure(size, args.steps, prec, args.device) for size in args.sizes for prec in args.precisions]
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps(rows, indent=2))
    threads = os.environ.get("ICESPH_THREADS", "the machine's (2 here)")
    lines = [f"Produced by `python benchmarks/floating_plate.py {' '.join(sys.argv[1:])}` on {args.device}, "
             f"ICESPH_THREADS = {threads}.", "",
             "The floating-plate case (3D, h/4, hourglass control, water and dry top) with its radius set for the "
             "particle count; particle-steps/s over the timed steps after three warm-up steps; bytes per particle "
             "of every device array of the run (model, two states, solver and neighbour list, diagnostics).", "",
             "| particles | precision | steps | wall [s] | particle-steps/s | bytes per particle |", "|---|---|---|---|---|---|"]
    lines += [f"| {r['particles']} | {r['precision']} | {r['steps']} | {r['wall_seconds']:.1f} | "
              f"{r['particle_steps_per_second']:.3g} | {r['bytes_per_particle']:.0f} |" for r in rows]
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
