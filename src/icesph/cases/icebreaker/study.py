"""Validation studies of the icebreaker in level ice, each writing into docs/results/icebreaker/ with its command.

``python -m icesph.cases.icebreaker.study resistance DIR [DIR ...]``: the completed points of the speed
sweeps in the DIRs (``icesph sweep icebreaker-reduced-60mm --vary setup.speed=... --out DIR``; a run's end
time may differ from point to point, so one folder a speed is fine) collected into the resistance table and
the paper's Fig. 18 (``resistance.md``, ``resistance.png``), R against the stem's way into the ice
(``penetration.md``, ``penetration.png``: :mod:`icesph.cases.icebreaker.penetration`), and for each point its
check, its breaking measures and its pictures (R(t), the hull's load, plan views, the bow; drawn again) under
``<case>_v<speed>/``.

``python -m icesph.cases.icebreaker.study far-field DIR [DIR ...]``: how much of each run's step goes to
ice far from the hull that moves little, from the snapshots inside the resistance window
(``far_field.md``): the issue's question whether a cheaper far field would pay.

``python -m icesph.cases.icebreaker.study water-drag DIR [DIR ...]``: runs of one case without and with a
quadratic water drag on the ice (``icesph sweep ... --set water.drag_quadratic=...``), at two speeds or more:
what the drag does to R and to its trend with the speed (``water_drag.md``, ``water_drag.png``:
:mod:`icesph.cases.icebreaker.water_drag`). A what-if; the shipped cases have no drag.

``python -m icesph.cases.icebreaker.study sheet-width DIR [DIR ...]``: runs of one case that differ in
``setup.sheet_width`` alone (``icesph sweep ... --set setup.sheet_width=...``): whether R depends on how far
the clamped sides stand from the hull, against the issue's 2% bar for a cheaper far field
(``sheet_width.md``, ``sheet_width.png``: :mod:`icesph.cases.icebreaker.sheet_width`).
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

import numpy as np

from ...io.timeseries import read_timeseries
from ...errors import OutputError
from ...sweep import collect_all, completed_points, require_sweep_folders
from ...water import characteristic_length
from ..studies import RESULTS
from ...io.snapshots import body_index
from . import SHIP_INDEX, check, details, postprocess, resistance_window

OUT = RESULTS / "icebreaker"


def _command() -> str:
    return f"python -m icesph.cases.icebreaker.study {' '.join(sys.argv[1:])}"


def resistance_study(folders, results: Path = OUT) -> list[Path]:
    results.mkdir(parents=True, exist_ok=True)
    written = []
    for path in collect_all(folders):
        if path.name in ("resistance.md", "resistance.png", "penetration.md", "penetration.png"):
            target = results / path.name
            shutil.copyfile(path, target)
            if target.suffix == ".md":
                target.write_text(f"Produced by `{_command()}` (copied from `icesph sweep --collect`).\n\n"
                                  + target.read_text())
            written.append(target)
    for cfg, where in completed_points(folders):
        series = read_timeseries(where / "timeseries.csv")
        folder = results / f"{cfg.case.name}_v{cfg.setup.speed:g}"
        folder.mkdir(parents=True, exist_ok=True)
        wall = json.loads((where / "summary.json").read_text())
        if "first_step" not in wall:  # written before summaries said where the last invocation started
            last = "its last invocation, which may have been a resume,"
        elif wall["first_step"]:
            last = f"the last {wall.get('steps', 0) - wall['first_step']} of them (from a resume)"
        else:
            last = "all of them"
        lines = [f"Produced by `{_command()}` from the run in `{where}` ({wall.get('steps', '?')} steps, "
                 f"{wall.get('particles', '?')} particles; {last} in {wall.get('wall_seconds', 0):.0f} s of wall "
                 f"time, {wall.get('particle_steps_per_second', 0):.3g} particle-steps/s).", "",
                 "| check | measured | reference | criterion | pass |", "|---|---|---|---|---|"]
        for c in check(where, series, cfg):
            lines.append(f"| {c.name} | {c.measured:.4g} | {c.reference:.4g} | {c.tolerance} | "
                         f"{c.verdict} |")
        lines += ["", *[f"- {d}" for d in details(where, series, cfg)]]
        (folder / "check.md").write_text("\n".join(lines) + "\n")
        written.append(folder / "check.md")
        postprocess(where, series, cfg)  # the pictures again, with this version (the hull's load and parts)
        for png in sorted(where.glob("*.png")):
            if png.name.startswith(("ice_resistance", "breaking_", "hull_load")):
                shutil.copyfile(png, folder / png.name)
                written.append(folder / png.name)
    return written


def far_field(folders, results: Path = OUT, quiet_fraction: float = 0.01) -> Path:
    """For each completed run: over its snapshots inside the resistance window, the share of the ice, and of
    the ice's pair work (each particle weighted by its neighbours within 2h, the pair passes' cost), taken by
    ice that has not yielded and moves slower than ``quiet_fraction`` of the ship, and how far that ice is
    from the hull (in l_c). The hull's and the clamps' dummy particles are reported apart."""
    import h5py
    from scipy.spatial import cKDTree

    rows = []
    for cfg, where in completed_points(folders):
        s, dx = cfg.setup, cfg.numerics.spacing
        h = cfg.numerics.h_over_dx * dx
        start, end = resistance_window(cfg)
        lc = characteristic_length(cfg.material.youngs_modulus, cfg.material.poisson_ratio, s.thickness,
                                   cfg.water.density, abs(cfg.physics.gravity[2]))
        acc = []
        for snap in sorted((where / "snapshots").glob("snap_*.h5")):
            with h5py.File(snap, "r") as f:
                t = float(f.attrs["time"])
                if not (start <= t <= end):
                    continue
                x, v, eps, body = f["position"][...], f["velocity"][...], f["plastic_strain"][...], f["body"][...]
                ship = body == body_index(f, "ship", SHIP_INDEX)
            ice = body < 0
            nbr = cKDTree(x).query_ball_point(x[ice], 2.0 * h, return_length=True).astype(float)
            quiet = (eps[ice] <= 0.0) & (np.linalg.norm(v[ice], axis=1) < quiet_fraction * s.speed)
            dist = cKDTree(x[ship]).query(x[ice], k=1)[0] / lc
            acc.append(dict(t=t, ice=ice.mean(), quiet=quiet.mean(), work=nbr[quiet].sum() / nbr.sum(),
                            far1=(quiet & (dist > 1.0)).mean(), far2=(quiet & (dist > 2.0)).mean(),
                            near_quiet=float(np.median(dist[quiet])) if quiet.any() else float("nan")))
        if not acc:
            continue
        m = {k: float(np.mean([a[k] for a in acc])) for k in acc[0]}
        rows.append([cfg.case.name, f"{s.speed:g}", f"{start:.3g}-{end:.3g}", len(acc), f"{m['ice']:.3f}",
                     f"{m['quiet']:.3f}", f"{m['work']:.3f}", f"{m['far1']:.3f}", f"{m['far2']:.3f}",
                     f"{m['near_quiet']:.2f}"])
    from ..studies import write_table

    results.mkdir(parents=True, exist_ok=True)
    return write_table(
        results / "far_field.md", "icesph.cases.icebreaker.study",
        "How much of the icebreaker's step goes to ice that does little. Over the snapshots inside the "
        f"resistance window: the ice's share of all particles (the rest are the hull's and the clamps' dummy "
        f"particles); the share of the ice that has not yielded and moves slower than {quiet_fraction:g} V "
        "('quiet'); the quiet ice's share of the ice's pair work (each particle weighted by its neighbours "
        "within 2h); the shares of the ice quiet and more than 1 or 2 l_c from the hull; the median distance of "
        "the quiet ice from the hull.",
        ["case", "V [m/s]", "window [s]", "snapshots", "ice / all", "quiet / ice", "quiet work / ice work",
         "quiet, > 1 l_c", "quiet, > 2 l_c", "median distance [l_c]"], rows)


def _series(folders) -> list:
    """(cfg, time series) of each completed point in the sweep ``folders``."""
    return [(cfg, read_timeseries(where / "timeseries.csv")) for cfg, where in completed_points(folders)]


def water_drag(folders, results: Path = OUT) -> list[Path]:
    from .water_drag import write_water_drag

    return write_water_drag(_series(folders), results, _command())


def sheet_width(folders, results: Path = OUT) -> list[Path]:
    from .sheet_width import write_sheet_width

    return write_sheet_width(_series(folders), results, _command())


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m icesph.cases.icebreaker.study")
    parser.add_argument("study", choices=["resistance", "far-field", "water-drag", "sheet-width"])
    parser.add_argument("folders", nargs="+", help="sweep folders (icesph sweep --out)")
    parser.add_argument("--results", default=str(OUT))
    args = parser.parse_args(argv)
    try:
        require_sweep_folders(args.folders)  # before any study starts writing
    except OutputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if args.study == "resistance":
        for path in resistance_study(args.folders, Path(args.results)):
            print(path)
    elif args.study in ("water-drag", "sheet-width"):
        for path in (water_drag if args.study == "water-drag" else sheet_width)(args.folders, Path(args.results)):
            print(path)
    else:
        print(far_field(args.folders, Path(args.results)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
