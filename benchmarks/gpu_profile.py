"""A static GPU profile of a 3D ice step, without a GPU (not a test).

For each kernel of the step (float32, built ahead of time for sm_90 as in tests/test_cuda_build.py): the
registers per thread, stack/local (spill) and shared memory bytes from the cubin (``cuobjdump
--dump-resource-usage``, PyPI package ``nvidia-cuda-cuobjdump``: ``pip install -e '.[benchmark]'``), the
occupancy on an H100 that the registers allow, and the bytes each kernel reads and writes per particle
(benchmarks/kernel_traffic.py: counted from the kernel's source, its arguments' element sizes and the
neighbour counts of a 3D lattice at the case's h/dx and skin). From those, a roofline estimate: a step that
only streams memory, at the H100's 3.35 TB/s and the H200's 4.8 TB/s.

    python benchmarks/gpu_profile.py                       # the sloping structure's ice in 3D, with friction
    python benchmarks/gpu_profile.py --case "three-point-bending" --out /tmp/tpb

Writes benchmarks/results/gpu_profile.{md,csv}.
"""

from __future__ import annotations

import argparse
import csv
import math
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))

from kernel_traffic import Scenario, kernel_traffic  # noqa: E402

from icesph._warp import init  # noqa: E402

#: H100 SXM (sm_90) per SM: registers, resident threads, resident blocks; register allocation unit (per warp)
REGS_PER_SM, THREADS_PER_SM, BLOCKS_PER_SM, REG_UNIT_PER_WARP, MAX_REGS = 65536, 2048, 32, 256, 255
BLOCK_DIM = 256  # Warp's default block size
BANDWIDTH = {"H100 (3.35 TB/s)": 3.35e12, "H200 (4.8 TB/s)": 4.8e12}

#: the kernels of one step over the ice particles, in launch order (the neighbour rebuild's separately)
ICE_STEP = ["midstep", "rates", "constitutive", "momentum", "check_moved"]
REBUILD = ["bin_particles", "radix_sort", "clear_table", "find_cell_ranges", "collect_neighbors", "store_ref"]
#: the rebuild kernel that a neighbour search does not launch
NOT_LAUNCHED = {"list": "store_ref", "cells": "collect_neighbors"}
BODY = ["dummy_stress", "body_impulse"]


def cuobjdump() -> str:
    exe = shutil.which("cuobjdump")
    if exe:
        return exe
    try:
        import nvidia

        for base in nvidia.__path__:
            for p in Path(base).glob("**/bin/cuobjdump"):
                return str(p)
    except ImportError:
        pass
    raise SystemExit("cuobjdump not found: pip install -e '.[benchmark]' (package nvidia-cuda-cuobjdump)")


def resource_usage(cubin: Path, exe: str) -> dict:
    out = subprocess.run([exe, "--dump-resource-usage", str(cubin)], capture_output=True, text=True, check=True).stdout
    usage = {}
    for fn, body in re.findall(r"Function (\S+):\s*\n\s*(REG:.*)", out):
        if fn.endswith("_cuda_kernel_forward"):
            usage = {k: int(v) for k, v in re.findall(r"(\w+(?:\[\d+\])?):(\d+)", body)}
    return usage


def occupancy(regs: int) -> tuple[float, int]:
    """(fraction of the SM's 2048 threads resident, blocks per SM) for blocks of BLOCK_DIM threads."""
    regs = max(regs, 1)
    per_warp = math.ceil(regs * 32 / REG_UNIT_PER_WARP) * REG_UNIT_PER_WARP
    warps_by_regs = REGS_PER_SM // per_warp
    blocks = min(warps_by_regs // (BLOCK_DIM // 32), THREADS_PER_SM // BLOCK_DIM, BLOCKS_PER_SM)
    return blocks * BLOCK_DIM / THREADS_PER_SM, blocks


def neighbour_counts(spec) -> dict:
    """Listed and in-support neighbours of interior particles of a 3D lattice at the case's h/dx and skin,
    the particles per cell of the grid, and the neighbour table's width."""
    import warp as wp

    from icesph.integration.solver import _default_max_neighbors
    from icesph.neighbors import NeighborList
    from icesph.types import scalar_type

    side = 18
    dx = 1.0
    h = spec.h_over_dx * dx
    skin = spec.options.neighbor_skin * h
    g = np.arange(side) * dx
    x = np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3)
    F = scalar_type("float64")
    width = spec.options.max_neighbors or _default_max_neighbors(3, (2.0 * h + skin) / (2.0 * dx))
    nl = NeighborList(len(x), 3, F, 2.0 * h, width, "cpu", skin=skin)
    nl.build(wp.array(x, dtype=wp.vec3d, device="cpu"))
    count, index = nl.count.numpy(), nl.rows()
    reach = 2.0 * h + skin
    inner = np.all((x > g[0] + reach) & (x < g[-1] - reach), axis=1)
    listed = count[inner].mean()
    support = np.mean([np.sum(np.linalg.norm(x[index[i, : count[i]]] - x[i], axis=1) < 2.0 * h)
                       for i in np.nonzero(inner)[0]])
    from icesph.integration.solver import NEIGHBOR_MARGIN

    if not spec.options.max_neighbors:  # the solver's rule (neighbor_capacities) on this lattice
        width = min(width, int(math.ceil(NEIGHBOR_MARGIN * int(count.max()) / 8.0) * 8))
    return {"listed": float(listed), "support": float(support), "per_cell": float((reach / dx) ** 3),
            "width": int(width), "table_slots_per_particle": float(nl.table_size / len(x))}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--case", default="sloping-structure setup.friction_coefficient=0.2",
                   help="label of a specialisation of icesph.cases.specialisations (without the suffix)")
    p.add_argument("--arch", type=int, default=90)
    p.add_argument("--search", choices=("list", "cells"), default="list",
                   help="numerics.neighbor_search of the run (cells: no neighbour table, the pair kernels walk the cells)")
    p.add_argument("--rebuild-interval", type=float, default=10.0,
                   help="steps between neighbour rebuilds for the amortised figure (the worst case, 1, is shown too)")
    p.add_argument("--out", help="output stem (default benchmarks/results/gpu_profile)")
    args = p.parse_args()
    init()
    from icesph.cases.specialisations import case_specialisations
    from icesph.integration.cuda_build import build_cuda, run_kernels

    specs = [s for s in case_specialisations(dims=(3,), precisions=("float32",)) if s.label.startswith(args.case + " (")]
    if not specs:
        raise SystemExit(f"no specialisation {args.case!r}; see icesph.cases.specialisations.case_specialisations")
    spec = specs[0]
    if args.search != spec.options.neighbor_search:
        import dataclasses

        spec = dataclasses.replace(spec, options=dataclasses.replace(spec.options, neighbor_search=args.search),
                                   label=f"{spec.label}, neighbor_search = {args.search}")
    kernels = run_kernels(spec)
    exe = cuobjdump()
    build_dir = Path(tempfile.gettempdir()) / "icesph-gpu-profile"
    build_dir.mkdir(exist_ok=True)
    built = build_cuda(kernels.values(), archs=(args.arch,), module_dir=build_dir)
    nc = neighbour_counts(spec)
    opts = spec.options
    facts = {
        "i >= solid_count": False, "i < solid_count": True, "i >= strained_count": False, "i < strained_count": True,
        "j < solid_count": True, "j >= solid_count": False, "j < strained_count": True, "j >= strained_count": False,
        "p.hourglass > F(0.0)": opts.hourglass > 0, "p.stress_eps > F(0.0)": opts.artificial_stress_epsilon > 0,
        "p.water_on != 0": opts.water is not None, "i == 0": False, "rebuild[0] == 0": False,
        "kick > F(0.0)": True, "speed <= speed_limit": True,
    }
    # of the candidates in the 27 cells around a particle, those within the list's reach
    fractions = {"wp.dot(d, d) < radius_sq": nc["listed"] / (27 * nc["per_cell"])}
    ice = Scenario(listed=nc["listed"], support=nc["support"], per_cell=nc["per_cell"], facts=facts,
                   fractions=fractions, search=args.search)
    body_facts = dict(facts, **{"i >= solid_count": True, "i < solid_count": False, "i >= strained_count": True,
                                "i < strained_count": False})
    body = Scenario(listed=nc["listed"], support=nc["support"], per_cell=nc["per_cell"], facts=body_facts,
                    fractions=fractions, search=args.search)

    rows = []
    for name, k in kernels.items():
        if name in ("energies", "probes", "reset_flag", "body_motion", NOT_LAUNCHED[args.search]):
            continue  # diagnostics (every output interval) and one-thread launches
        u = resource_usage(Path(built[k.module.name][args.arch]), exe)
        occ, blocks = occupancy(u.get("REG", 0))
        t = kernel_traffic(k, body if name in BODY else ice)
        per = 1.0
        if name == "clear_table":
            per = nc["table_slots_per_particle"]  # one thread per hash-table slot
        rows.append({
            "kernel": name, "group": "body" if name in BODY else ("rebuild" if name in REBUILD else "step"),
            "registers": u.get("REG", 0), "stack_bytes": u.get("STACK", 0), "local_bytes": u.get("LOCAL", 0),
            "shared_bytes": u.get("SHARED", 0), "occupancy": occ, "blocks_per_sm": blocks,
            "read_bytes": t.reads * per, "write_bytes": t.writes * per, "ideal_bytes": t.ideal * per,
            "no_reuse_bytes": t.no_reuse * per, "gathers": t.gather_count * per,
        })
    # Warp's radix sort (CUB) of the n (key, value) int32 pairs: a pass per 8 bits of the hash, each reading
    # and writing both arrays
    bits = math.ceil(math.log2(nc["table_slots_per_particle"] * 1e6))
    sort_bytes = 16.0 * math.ceil(bits / 8)
    rows.append({"kernel": "radix_sort", "group": "rebuild", "registers": "", "stack_bytes": "", "local_bytes": "",
                 "shared_bytes": "", "occupancy": "", "blocks_per_sm": "", "read_bytes": sort_bytes / 2,
                 "write_bytes": sort_bytes / 2, "ideal_bytes": sort_bytes, "no_reuse_bytes": sort_bytes, "gathers": 0})

    step = [r for r in rows if r["group"] == "step"]
    rebuild = [r for r in rows if r["group"] == "rebuild"]
    totals = {}
    for key in ("ideal_bytes", "no_reuse_bytes"):
        s, rb = sum(r[key] for r in step), sum(r[key] for r in rebuild)
        totals[key] = {"every step": s + rb, f"every {args.rebuild_interval:g} steps": s + rb / args.rebuild_interval}

    stem = Path(args.out) if args.out else Path(__file__).parent / "results" / "gpu_profile"
    stem.parent.mkdir(parents=True, exist_ok=True)
    with open(f"{stem}.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})

    def fmt(v, spec=".0f"):
        return "" if v == "" else format(v, spec)

    lines = [
        f"# Static GPU profile: {spec.label}, sm_{args.arch}", "",
        f"Written by `{' '.join(['python', 'benchmarks/gpu_profile.py', *sys.argv[1:]])}` (no GPU needed). Registers, stack, local (spill) and "
        "shared memory from the cubin (`cuobjdump --dump-resource-usage`); occupancy on an H100 from the "
        f"registers alone (65536 per SM, 2048 threads per SM, blocks of {BLOCK_DIM}, allocation in units of "
        "256 per warp); bytes per particle (per hash-table slot for clear_table, per body particle for the "
        "body kernels) counted from each kernel's source (benchmarks/kernel_traffic.py) for an ice particle "
        f"among ice particles, with {nc['listed']:.1f} listed neighbours ({nc['support']:.1f} within 2h; "
        f"table width {nc['width']}), measured on a 3D lattice at h/dx = {spec.h_over_dx:g} and skin "
        f"{opts.neighbor_skin:g} h" + (f" (the cell walk tests {27 * nc['per_cell']:.0f} candidates a particle in the 27 "
                                        f"cells, {nc['per_cell']:.1f} per cell)" if args.search == "cells" else "")
        + ". *ideal*: every element a kernel touches read or written once (the "
        "neighbours' data reused through the caches); *no reuse*: each neighbour gather a 32-byte sector.", "",
        "| kernel | group | registers | stack+local [B] | shared [B] | occupancy (H100) | read [B/particle] | "
        "written [B/particle] | ideal [B] | no reuse [B] | gathers |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        spill = "" if r["stack_bytes"] == "" else r["stack_bytes"] + r["local_bytes"]
        lines.append(
            f"| {r['kernel']} | {r['group']} | {r['registers']} | {spill} | {r['shared_bytes']} | "
            f"{fmt(r['occupancy'], '.0%')} | {r['read_bytes']:.0f} | {r['write_bytes']:.0f} | "
            f"{r['ideal_bytes']:.0f} | {r['no_reuse_bytes']:.0f} | {r['gathers']:.0f} |")
    lines += ["", "Roofline estimate of the ice step (kernels of group *step*, plus the rebuild's as stated), "
              "memory-bound at the full bandwidth, in particle-steps/s:", "",
              "| traffic | rebuild | bytes per particle-step | " + " | ".join(BANDWIDTH) + " |",
              "|---|---|---|" + "---|" * len(BANDWIDTH)]
    for key, label in (("ideal_bytes", "ideal"), ("no_reuse_bytes", "no reuse")):
        for when, b in totals[key].items():
            lines.append(f"| {label} | {when} | {b:.0f} | " + " | ".join(f"{bw / b:.3g}" for bw in BANDWIDTH.values()) + " |")
    pair = [r for r in rows if r["kernel"] in ("rates", "momentum", "collect_neighbors", "dummy_stress", "body_impulse")]
    spills = [r["kernel"] for r in pair if (r["stack_bytes"] or 0) + (r["local_bytes"] or 0) > 0]
    lines += ["", f"Pair kernels with stack or local memory (spills): {', '.join(spills) if spills else 'none'}. "
              "The estimate assumes the bandwidth is reached, which takes enough loads in flight: at the "
              "occupancies above that is an upper bound, most of all for the pair kernels."]
    Path(f"{stem}.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
