"""Two threads on cores that another process also wants (not a test): the CPU graphs' waits spinning, or
yielding the core after :data:`icesph.integration.launcher.YIELD_AFTER` spins, side by side in one invocation.

A run on ``ICESPH_THREADS=2`` splits each big launch over two threads that meet at every split launch
(:mod:`icesph.integration.launcher`). A thread that waits by spinning keeps its core, so where another process
wants one of the two cores, the thread it waits for may not get one. Each configuration runs the case in a
fresh process (the worker thread is one per process): the waits yielding (as shipped) or only spinning
(``YIELD_AFTER = 0``), alone and beside a busy process (a Python loop that wants one core for as long as the
run lasts), in turn, ``--rounds`` rounds; the median of each.

    python benchmarks/threads_shared.py                 # writes benchmarks/results/threads_shared.{md,json}
    python benchmarks/threads_shared.py --steps 20 --rounds 1 --out /tmp/ts
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).resolve().parent / "results"

CHILD = r"""
import sys, time
from icesph.integration import launcher
if sys.argv[1] == "spin":
    launcher.YIELD_AFTER = 0
from icesph._warp import init
init()
from icesph.config import load_case
from icesph.run import Simulation
sim = Simulation(load_case(sys.argv[2], ['numerics.precision="float32"']))
sim.advance(3)
t0 = time.perf_counter()
sim.advance(int(sys.argv[3]))
sim.solver.check()
print((time.perf_counter() - t0) / int(sys.argv[3]))
"""

BUSY = "while True: pass"


def one(mode: str, case: str, steps: int, beside: str) -> float:
    """Wall time a step of the case, ``beside`` nothing ("alone"), a busy process ("busy"), or a second run of
    the same case with the same waits started with it ("run": the mean of the two)."""
    env = dict(os.environ, ICESPH_THREADS="2")
    hog = subprocess.Popen([sys.executable, "-c", BUSY]) if beside == "busy" else None
    runs = [subprocess.Popen([sys.executable, "-c", CHILD, mode, case, str(steps)], env=env,
                             stdout=subprocess.PIPE, text=True) for _ in range(2 if beside == "run" else 1)]
    try:
        outs = [r.communicate()[0] for r in runs]
    finally:
        if hog is not None:
            hog.kill()
            hog.wait()
    if any(r.returncode for r in runs):
        raise RuntimeError(f"a run failed ({mode}, beside {beside})")
    return float(np.mean([float(o.strip().splitlines()[-1]) for o in outs]))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python benchmarks/threads_shared.py")
    p.add_argument("--case", default="icebreaker-reduced-60mm")
    p.add_argument("--steps", type=int, default=60)
    p.add_argument("--rounds", type=int, default=2)
    p.add_argument("--out", help="output stem (default benchmarks/results/threads_shared)")
    args = p.parse_args(argv)
    configs = [(mode, beside) for beside in ("alone", "busy", "run") for mode in ("yield", "spin")]
    times = {c: [] for c in configs}
    for _ in range(args.rounds):
        for mode, busy in configs:
            times[(mode, busy)].append(one(mode, args.case, args.steps, busy))
    med = {c: float(np.median(v)) for c, v in times.items()}
    out = Path(args.out or RESULTS / "threads_shared")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps(
        {"case": args.case, "steps": args.steps, "rounds": args.rounds,
         "runs": [{"waits": m, "beside": b, "step_seconds": times[(m, b)]} for m, b in configs]},
        indent=2))
    lines = [f"Produced by `python benchmarks/threads_shared.py {' '.join(sys.argv[1:] if argv is None else argv)}` "
             f"on this machine ({os.cpu_count()} cores), {time.strftime('%Y-%m-%d')}.", "",
             f"`{args.case}` in float32 on ICESPH_THREADS = 2, {args.steps} steps after three warm-up steps, each "
             "configuration in a fresh process, in turn, the median of "
             f"{args.rounds} rounds. Beside a busy process: a Python loop that wants one core throughout; beside a run: "
             "two runs of the case with the same waits started together (the mean of their two).", "",
             "| waits | alone: wall a step [s] | beside a busy process [s] | slow-down | beside a second run [s] | "
             "slow-down |", "|---|---|---|---|---|---|"]
    for mode, label in (("spin", "spin only (YIELD_AFTER = 0)"), ("yield", "yield after spinning (shipped)")):
        a, b, c = med[(mode, "alone")], med[(mode, "busy")], med[(mode, "run")]
        lines.append(f"| {label} | {a:.4g} | {b:.4g} | {b / a:.2f} | {c:.4g} | {c / a:.2f} |")
    ratio = {k: med[("spin", k)] / med[("yield", k)] for k in ("alone", "busy", "run")}
    lines += ["", f"The spinning waits over the yielding ones, wall a step: alone {ratio['alone']:.2f}, beside a busy "
              f"process {ratio['busy']:.2f}, beside a second run {ratio['run']:.2f}."]
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
