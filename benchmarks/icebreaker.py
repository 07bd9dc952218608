"""Throughput and memory of the 3D icebreaker in level ice (not a test), and what the full cases would take.

For each case in ``--cases`` (default: the two reduced cases a CPU can take), in each precision: the case
as shipped (hull, clamped sheet, water with the dry top, hull-ice friction), built on ``--device``, three
warm-up steps, then ``--steps`` timed steps from t = 0 (the ship still short of the ice, so the pair
passes see the sheet's own neighbours; in contact, the few hundred particles at the bow have more).
Reports particle-steps/s and the bytes per particle of every device array the run holds (model, both
states, solver with its neighbour list, diagnostics: :mod:`icesph.memory`).

With ``--full`` it also builds the full cases (``icebreaker``, ``icebreaker-60mm``) without stepping them,
for their particle count, time step, step count and memory, and puts their particle-steps per speed against
the static GPU estimate of ``benchmarks/results/gpu_profile.md`` (its roofline rows; no GPU has measured
them yet), which gives the time per speed and for a five-speed sweep on one H100 and one H200.

    python benchmarks/icebreaker.py                       # writes benchmarks/results/icebreaker.{md,json}
    python benchmarks/icebreaker.py --full                # and the full cases' projection
    python benchmarks/icebreaker.py --steps 5 --precisions float64 --out /tmp/ib
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
import time
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).resolve().parent / "results"
SPEEDS = 5  # the paper's 1 to 5 kn


def water_overrides(case: str, depth: float) -> list[str]:
    """The case with water as particles ``depth`` [m] deep at the default spacing ratio (2 in 3D): a tank
    0.1 m clear of the whole hull (the water needs all of it) and of the sheet's clamps, a sound speed of
    10.5 sqrt(2 g depth) (its bound, with a margin; the ship is slower)."""
    import math

    from icesph.cases.icebreaker.case import hull_surface
    from icesph.config import load_case

    base = load_case(case, ["setup.hull_keep_length=0"])
    s, dx = base.setup, base.numerics.spacing
    v = hull_surface(base).vertices
    clamp = 3 * dx
    x = [min(float(v[:, 0].min()), 0.0) - 0.1, max(float(v[:, 0].max()), s.sheet_length + clamp) + 0.1]
    y = 0.5 * max(s.sheet_width + 2 * clamp, float(np.ptp(v[:, 1]))) + 0.1
    c0 = math.ceil(10.5 * math.sqrt(2.0 * 9.81 * depth))
    return ["setup.hull_keep_length=0", 'water.model="particles"', f"water.depth={depth}",
            f"water.tank_x=[{x[0]:.3f}, {x[1]:.3f}]", f"water.tank_y=[{-y:.3f}, {y:.3f}]", f"water.sound_speed={c0}"]


def measure(case: str, steps: int, precision: str, device: str, search: str = "list", extra=()) -> dict:
    from icesph.config import load_case
    from icesph.memory import device_bytes
    from icesph.run import Simulation

    cfg = load_case(case, [f'numerics.precision="{precision}"', f'numerics.neighbor_search="{search}"'] + list(extra))
    t0 = time.perf_counter()
    sim = Simulation(cfg, device)
    built = time.perf_counter() - t0
    row = {"case": case, "precision": precision, "search": search, "particles": sim.model.particle_count,
           "solid": int(sim.model.solid_count) if hasattr(sim.model, "solid_count") else None,
           "dt": sim.dt, "ice_substeps": sim.substeps, "steps_per_run": int(round(cfg.time.end_time / sim.dt)), "end_time": cfg.time.end_time,
           "build_seconds": built, "water": int(sim.model.water_count),
           "tank": int(sim.tank["tank_particles"]) if sim.tank else 0}
    row["bodies"] = row["particles"] - (row["solid"] or 0) - row["water"] - row["tank"]
    if steps:
        sim.advance(3)  # compile and warm up
        t0 = time.perf_counter()
        sim.advance(steps)
        sim.solver.check()
        wall = time.perf_counter() - t0
        row.update(steps=steps, wall_seconds=wall, particle_steps_per_second=row["particles"] * steps / wall)
    total = device_bytes({"model": sim.model, "solver": sim.solver, "state": sim.state, "spare": sim.spare,
                          "diagnostics": sim.diagnostics})
    row["bytes_per_particle"] = total / row["particles"]
    row["device_bytes"] = total
    return row


def roofline(search: str = "list") -> list[dict]:
    """The roofline rows of benchmarks/results/gpu_profile.md (gpu_profile_cells.md for the cell walk):
    traffic, rebuild, H100 and H200 particle-steps/s."""
    path = RESULTS / ("gpu_profile_cells.md" if search == "cells" else "gpu_profile.md")
    rows = []
    for line in path.read_text().splitlines():
        m = re.match(r"\|\s*(ideal|no reuse)\s*\|\s*(every [^|]+?)\s*\|\s*[\d.]+\s*\|\s*([\d.e+]+)\s*\|\s*([\d.e+]+)\s*\|",
                     line)
        if m:
            rows.append({"traffic": m[1], "rebuild": m[2], "h100": float(m[3]), "h200": float(m[4])})
    return rows


def hours(seconds: float) -> str:
    return f"{seconds / 60:.0f} min" if seconds < 5400 else f"{seconds / 3600:.1f} h"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python benchmarks/icebreaker.py")
    p.add_argument("--cases", nargs="*", default=["icebreaker-reduced", "icebreaker-reduced-60mm"])
    p.add_argument("--steps", type=int, default=20)
    p.add_argument("--precisions", nargs="*", default=["float64", "float32"])
    p.add_argument("--device", default="cpu")
    p.add_argument("--full", action="store_true", help="also build the full cases (no steps) and project them")
    p.add_argument("--search", choices=("list", "cells"), default="list",
                   help="numerics.neighbor_search of every run (cells: no neighbour table)")
    p.add_argument("--water", type=float, metavar="DEPTH",
                   help="measure each case dry and with water as particles this deep [m], side by side "
                        "(writes icebreaker_water.{md,json})")
    p.add_argument("--skip-ab", action="store_true",
                   help="with --water: time each case dry and wet with the ice sub-stepped, with and without the "
                        "skip of the body rows that meet no ice, in turn (writes icebreaker_skip.{md,json})")
    p.add_argument("--far-face-ab", action="store_true",
                   help="time each case wet with the ice sub-stepped, with and without the far face's columns above "
                        "the sheet for the coarse water, in turn (writes icebreaker_far_face.{md,json})")
    p.add_argument("--out", help="output stem (default benchmarks/results/icebreaker, icebreaker_cells with --search "
                                 "cells, icebreaker_water with --water)")
    args = p.parse_args(argv)
    if args.skip_ab:
        return skip_table(args, argv)
    if args.far_face_ab:
        return far_face_table(args, argv)
    if args.water is not None:
        return water_table(args, argv)
    args.out = args.out or str(RESULTS / ("icebreaker_cells" if args.search == "cells" else "icebreaker"))

    rows = [measure(case, args.steps, prec, args.device, args.search) for case in args.cases for prec in args.precisions]
    full = [measure(case, 0, "float32", "cpu", args.search)
            for case in (["icebreaker", "icebreaker-60mm"] if args.full else [])]
    lines_roof = roofline(args.search) if full else []
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps({"measured": rows, "full": full, "roofline": lines_roof}, indent=2))
    threads = os.environ.get("ICESPH_THREADS", "the machine's (2 here)")
    lines = [f"Produced by `python benchmarks/icebreaker.py {' '.join(sys.argv[1:] if argv is None else argv)}` on "
             f"{args.device}, ICESPH_THREADS = {threads}.", "",
             "The icebreaker cases as shipped (hull, clamped sheet, water and dry top, hull-ice friction); "
             "particle-steps/s over the timed steps after three warm-up steps, from t = 0 (the ship short of the "
             "ice); bytes per particle of every device array of the run (model, two states, solver and neighbour "
             f"list, diagnostics). A run: the case's end time over its time step. Neighbour search: "
             f"`{args.search}`.", "",
             "| case | particles | precision | dt [s] | steps a run | timed steps | wall [s] | particle-steps/s | "
             "bytes per particle | a run at this rate |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        rate = r.get("particle_steps_per_second")
        run = hours(r["particles"] * r["steps_per_run"] / rate) if rate else ""
        lines.append(f"| {r['case']} | {r['particles']} | {r['precision']} | {r['dt']:.4g} | {r['steps_per_run']} | "
                     f"{r.get('steps', '')} | {r.get('wall_seconds', 0):.1f} | {rate:.3g} | "
                     f"{r['bytes_per_particle']:.0f} | {run} |")
    if full:
        lines += ["", "The full cases (float32, built on the CPU and not stepped): particle-steps per speed (the case's "
                  "end time over its time step, times the particles), memory, and the time per speed and for a "
                  f"{SPEEDS}-speed sweep at the static GPU estimate (benchmarks/results/"
                  f"{'gpu_profile_cells.md' if args.search == 'cells' else 'gpu_profile.md'}; an upper "
                  "bound on speed, not a measurement: no GPU has run them).", "",
                  "| case | particles | dt [s] | steps a speed | particle-steps a speed | memory [GB] | estimate | "
                  "H100: a speed | H100: the sweep | H200: a speed |", "|---|---|---|---|---|---|---|---|---|---|"]
        for r in full:
            ps = r["particles"] * r["steps_per_run"]
            for roof in lines_roof:
                lines.append(f"| {r['case']} | {r['particles']} | {r['dt']:.4g} | {r['steps_per_run']} | {ps:.3g} | "
                             f"{r['device_bytes'] / 1e9:.2f} | {roof['traffic']}, rebuild {roof['rebuild']} | "
                             f"{hours(ps / roof['h100'])} | {hours(SPEEDS * ps / roof['h100'])} | "
                             f"{hours(ps / roof['h200'])} |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


def water_table(args, argv) -> int:
    """What water as particles adds to each case: particles by phase, time step, step time and memory, the
    case dry and wet built and timed one after the other in this invocation."""
    rows = []
    for case in args.cases:
        wet = water_overrides(case, args.water)
        for prec in args.precisions:
            dry = measure(case, args.steps, prec, args.device, args.search)
            water = measure(case, args.steps, prec, args.device, args.search, wet)
            sub = measure(case, args.steps, prec, args.device, args.search, wet + ['water.ice_substeps="auto"'])
            rows.append({"case": case, "precision": prec, "dry": dry, "water": water, "substepped": sub,
                         "overrides": wet})
    out = Path(args.out or RESULTS / "icebreaker_water")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps({"depth": args.water, "rows": rows}, indent=2))
    threads = os.environ.get("ICESPH_THREADS", "the machine's (2 here)")
    lines = [f"Produced by `python benchmarks/icebreaker.py {' '.join(sys.argv[1:] if argv is None else argv)}` on "
             f"{args.device}, ICESPH_THREADS = {threads}.", "",
             f"What water as particles adds to the reduced icebreakers: each case as shipped (dry: buoyancy, Eq. 11) "
             f"and with water {args.water:g} m deep at the default spacing ratio (2: the water's spacing twice the "
             "ice's, h_w = 2 dx_w), built and timed one after the other, three warm-up steps and then the timed "
             "steps from t = 0. With water the whole hull carries particles (the dry case keeps its first 3 m) and "
             "the hull is as thick as the water's kernel reaches (8 layers for 3); the tank's walls, at the water's "
             "spacing, clear the hull and the sheet's clamps by 0.1 m. Bodies: the hull and the clamps. Bytes: "
             "every device array of the run (:mod:`icesph.memory`). The wet case twice: one step for both phases "
             "(the ice's), and with `water.ice_substeps = \"auto\"`, one step the water's with the ice's k steps "
             "inside it (:mod:`icesph.integration.multirate`); each row times the same number of its own steps, "
             "so the per simulated second column is what compares.", "",
             "| case | precision | water | ice steps k | ice | bodies | tank walls | water particles | all | dt [s] | "
             "wall a step [s] | wall per simulated second [s] | bytes per particle | memory [GB] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    kinds = {"dry": "buoyancy", "water": "particles", "substepped": "particles, ice sub-stepped"}
    for r in rows:
        for label, kind in kinds.items():
            m = r[label]
            lines.append(f"| {r['case']} | {r['precision']} | {kind} | {m['ice_substeps']} | "
                         f"{m['solid']} | {m['bodies']} | {m['tank']} | {m['water']} | {m['particles']} | "
                         f"{m['dt']:.4g} | {m['wall_seconds'] / m['steps']:.3g} | "
                         f"{m['wall_seconds'] / m['steps'] / m['dt']:.4g} | {m['bytes_per_particle']:.0f} | "
                         f"{m['device_bytes'] / 1e9:.2f} |")

    def per_second(m):
        return m["wall_seconds"] / m["steps"] / m["dt"]

    lines += ["", "| case | precision | particles, water over dry | step time, water over dry | memory, water over dry "
              "| simulated second, water over dry | the same, ice sub-stepped | sub-stepping's speed-up |",
              "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        d, w, s = r["dry"], r["water"], r["substepped"]
        lines.append(f"| {r['case']} | {r['precision']} | {w['particles'] / d['particles']:.2f} | "
                     f"{(w['wall_seconds'] / w['steps']) / (d['wall_seconds'] / d['steps']):.1f} | "
                     f"{w['device_bytes'] / d['device_bytes']:.1f} | {per_second(w) / per_second(d):.1f} | "
                     f"{per_second(s) / per_second(d):.1f} | {per_second(w) / per_second(s):.2f} |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


def _ab_json(args, stem: str, depth: float, rows: list) -> Path:
    """Write the rows of a side-by-side timing to ``--out`` (default benchmarks/results/<stem>).json; the stem."""
    out = Path(args.out or RESULTS / stem)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps({"depth": depth, "rows": rows}, indent=2))
    return out


def _produced_by(args, argv) -> list[str]:
    """The first lines of a results page: the command, the device and the threads."""
    threads = os.environ.get("ICESPH_THREADS", "the machine's (2 here)")
    return [f"Produced by `python benchmarks/icebreaker.py {' '.join(sys.argv[1:] if argv is None else argv)}` on "
            f"{args.device}, ICESPH_THREADS = {threads}.", ""]


def _both_ways(cfg, device: str, switch: str) -> dict:
    """``cfg`` built with the solver's module switch ``switch`` on and off, three warm-up steps each (the
    compile): {True: Simulation, False: Simulation}; the switch left on."""
    from icesph.integration import solver
    from icesph.run import Simulation

    sims = {}
    for on in (True, False):
        setattr(solver, switch, on)
        sims[on] = Simulation(cfg, device)
        sims[on].advance(3)
    setattr(solver, switch, True)
    return sims


def _in_turn(sims: dict, steps: int, rounds: int) -> dict:
    """Wall seconds a step of each of ``sims`` (by key), ``rounds`` rounds of ``steps`` steps, the runs in turn."""
    walls = {key: [] for key in sims}
    for _ in range(rounds):
        for key, sim in sims.items():
            t0 = time.perf_counter()
            sim.advance(steps)
            sim.solver.check()
            walls[key].append((time.perf_counter() - t0) / steps)
    return walls


def skip_table(args, argv, rounds: int = 3) -> int:
    """The skip of the rows that meet no ice (:func:`icesph.neighbors.access.meets_solid_func`) on and off,
    side by side: each case dry and wet with the ice sub-stepped (water ``--water`` deep), built both ways,
    then timed in turn, ``rounds`` rounds of ``--steps`` steps each, the median round reported."""
    from icesph.config import load_case

    rows = []
    depth = 0.7 if args.water is None else args.water
    for case in args.cases:
        wet = water_overrides(case, depth) + ['water.ice_substeps="auto"']
        for prec in args.precisions:
            for label, extra in (("dry", []), ("wet, ice sub-stepped", wet)):
                cfg = load_case(case, [f'numerics.precision="{prec}"', f'numerics.neighbor_search="{args.search}"']
                                + extra)
                sims = _both_ways(cfg, args.device, "MARK_SOLID_ROWS")
                walls = _in_turn(sims, args.steps, rounds)
                m = sims[True].model
                rows.append({"case": case, "precision": prec, "run": label, "steps": args.steps, "rounds": rounds,
                             "particles": m.particle_count, "flagged": m.body_end - m.solid_count,
                             "rows_meeting_ice": int(sims[True].solver.neighbors.meets_solid.numpy().sum()),
                             "step_seconds_skip": walls[True], "step_seconds_walk_all": walls[False]})
                del sims
    out = _ab_json(args, "icebreaker_skip", depth, rows)
    lines = _produced_by(args, argv) + [
             "The passes that take only the ice's pairs (the dummies' stress by Eq. 9 and the ice's force on each "
             "body) skip the clamp, body and tank particles whose reach held no ice at the neighbour list's last "
             "build (`neighbors/access.py`, `meets_solid_func`; the figures are the same bit for bit, "
             "tests/test_neighbor_search.py). Each reduced icebreaker dry (buoyancy) and in water "
             f"{depth:g} m deep with the ice sub-stepped, built twice, with the skip and with every row walked "
             f"(`MARK_SOLID_ROWS = False`), three warm-up steps each, then {rounds} rounds of {args.steps} steps, "
             "the two in turn, from t = 0 (the ship short of the ice); the median round.", "",
             "| case | precision | run | particles whose rows meet the ice, of the clamps', bodies' and tank's | "
             "wall a step, every row walked [s] | the same, with the skip [s] | speed-up |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        a, b = float(np.median(r["step_seconds_walk_all"])), float(np.median(r["step_seconds_skip"]))
        lines.append(f"| {r['case']} | {r['precision']} | {r['run']} | {r['rows_meeting_ice']} of {r['flagged']} | "
                     f"{a:.3g} | {b:.3g} | {a / b:.2f} |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


def far_face_table(args, argv, rounds: int = 3) -> int:
    """The far face's columns (:mod:`icesph.sph.fluid`) on and off, side by side: each case wet (water
    ``--water`` deep, at the 3D default of twice the ice's spacing) with the ice sub-stepped, built both ways,
    then timed in turn, ``rounds`` rounds of ``--steps`` steps each, the median round reported."""
    from icesph.config import load_case

    rows = []
    depth = 0.7 if args.water is None else args.water
    for case in args.cases:
        wet = water_overrides(case, depth) + ['water.ice_substeps="auto"']
        for prec in args.precisions:
            cfg = load_case(case, [f'numerics.precision="{prec}"', f'numerics.neighbor_search="{args.search}"'] + wet)
            sims = _both_ways(cfg, args.device, "FAR_FACE")
            walls = _in_turn(sims, args.steps, rounds)
            m = sims[True].model
            rows.append({"case": case, "precision": prec, "steps": args.steps, "rounds": rounds,
                         "particles": m.particle_count, "water": m.water_count,
                         "far_face": sims[True].solver.features.water_ghosts,
                         "step_seconds_with": walls[True], "step_seconds_without": walls[False]})
            del sims
    out = _ab_json(args, "icebreaker_far_face", depth, rows)
    lines = _produced_by(args, argv) + [
             "Water coarser than the ice reaches past the sheet's top, and the far face's columns stand in for the "
             "ice that is not there (`icesph.sph.fluid`, the far face: per column in reach, one kernel value in "
             "the water's density rate and four in each momentum pass, the water's and the ice's, which takes "
             "the reaction). Each reduced icebreaker in water "
             f"{depth:g} m deep at twice the ice's spacing with the ice sub-stepped, built twice, with the columns "
             f"and without (`FAR_FACE = False`), three warm-up steps each, then {rounds} rounds of {args.steps} "
             "steps, the two in turn, from t = 0 (the ship short of the ice); the median round.", "",
             "| case | precision | particles (water) | columns on | wall a step, without [s] | with [s] | "
             "with / without |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        a, b = float(np.median(r["step_seconds_without"])), float(np.median(r["step_seconds_with"]))
        lines.append(f"| {r['case']} | {r['precision']} | {r['particles']} ({r['water']}) | "
                     f"{'yes' if r['far_face'] else 'no'} | {a:.3g} | {b:.3g} | {b / a:.2f} |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
