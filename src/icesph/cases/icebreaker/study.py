"""Validation studies of the icebreaker in level ice, each writing into docs/results/icebreaker/ with its command.

``python -m icesph.cases.icebreaker.study resistance DIR [DIR ...]``: the completed points of the speed
sweeps in the DIRs (``icesph sweep icebreaker-reduced-60mm --vary setup.speed=... --out DIR``; a run's end
time may differ from point to point, so one folder a speed is fine) collected into the resistance table and
the paper's Fig. 18 (``resistance.md``, ``resistance.png``), and for each point its check, its breaking
measures and its pictures (R(t), plan views, the bow) under ``<case>_v<speed>/``.

``python -m icesph.cases.icebreaker.study far-field DIR [DIR ...]``: how much of each run's step goes to
ice far from the hull that moves little, from the snapshots inside the resistance window
(``far_field.md``): the issue's question whether a cheaper far field would pay.

``python -m icesph.cases.icebreaker.study penetration DIR [DIR ...]``: R against how far the stem has gone
into the ice, for every run (``penetration.md``, ``penetration.png``): at one position the runs differ by
their speed alone, so this shows whether R depends on the speed, and whether it still climbs in the window.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

import numpy as np

from ...io.timeseries import read_timeseries
from ...sweep import collect_all, completed_points
from ...water import characteristic_length
from ..studies import RESULTS
from . import check, details, resistance_window

OUT = RESULTS / "icebreaker"


def _command() -> str:
    return f"python -m icesph.cases.icebreaker.study {' '.join(sys.argv[1:])}"


def resistance_study(folders, results: Path = OUT) -> list[Path]:
    results.mkdir(parents=True, exist_ok=True)
    written = []
    for path in collect_all(folders):
        if path.name in ("resistance.md", "resistance.png"):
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
        lines = [f"Produced by `{_command()}` from the run in `{where}` ({wall.get('steps', '?')} steps, "
                 f"{wall.get('particles', '?')} particles, {wall.get('wall_seconds', 0):.0f} s of wall time, "
                 f"{wall.get('particle_steps_per_second', 0):.3g} particle-steps/s).", "",
                 "| check | measured | reference | criterion | pass |", "|---|---|---|---|---|"]
        for c in check(where, series, cfg):
            lines.append(f"| {c.name} | {c.measured:.4g} | {c.reference:.4g} | {c.tolerance} | "
                         f"{c.verdict} |")
        lines += ["", *[f"- {d}" for d in details(where, series, cfg)]]
        (folder / "check.md").write_text("\n".join(lines) + "\n")
        written.append(folder / "check.md")
        for png in sorted(where.glob("*.png")):
            if png.name.startswith(("ice_resistance", "breaking_")):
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
            ice = body < 0
            ship = body == 0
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


def resistance_by_position(series, cfg, width: float = 0.2) -> tuple[np.ndarray, np.ndarray]:
    """R against how far the stem (at the waterline) has gone into the ice, x_s = V t - start_gap [m]: bin
    edges from 0 in steps of ``width`` [m], and the mean R [N] of the samples in each bin (nan in a bin with
    fewer than 5 samples)."""
    s = cfg.setup
    t, r = np.asarray(series["time"], float), -np.asarray(series["ship_fx"], float)
    xs = s.speed * t - s.start_gap
    edges = np.arange(0.0, xs.max() + width, width)
    k = np.digitize(xs, edges) - 1
    means = np.full(len(edges) - 1, np.nan)
    for b in range(len(means)):
        mine = k == b
        if mine.sum() >= 5:
            means[b] = float(np.mean(r[mine]))
    return edges, means


def speed_effect(points, width: float = 0.2) -> list[dict]:
    """For each thickness with runs at two speeds or more: R at the fastest over R at the slowest, bin by
    bin (mean, smallest, largest), over the stem positions inside both resistance windows (``window``) and
    over the bow's way in before them (``entry``: x_s from 0 to the bow's length), beside Lindqvist's ratio
    for the same speeds. ``points``: (cfg, series) pairs."""
    from . import estimates

    def way(cfg, t):
        return cfg.setup.speed * t - cfg.setup.start_gap

    out = []
    for thickness in sorted({cfg.setup.thickness for cfg, _ in points}):
        mine = sorted([(cfg, ser) for cfg, ser in points if cfg.setup.thickness == thickness],
                      key=lambda p: p[0].setup.speed)
        if len(mine) < 2:
            continue
        (slow, s_ser), (fast, f_ser) = mine[0], mine[-1]
        edges, r_s = resistance_by_position(s_ser, slow, width)
        r_f = resistance_by_position(f_ser, fast, width)[1]
        n = min(len(r_s), len(r_f))
        lo, hi, r_s, r_f = edges[:n], edges[1:n + 1], r_s[:n], r_f[:n]
        both = np.isfinite(r_s) & np.isfinite(r_f)
        start = max(way(c, resistance_window(c)[0]) for c in (slow, fast))
        end = min(way(c, resistance_window(c)[1]) for c in (slow, fast))
        entry = min(slow.setup.ship.bow_length, start)
        row = dict(thickness=thickness, slow=slow.setup.speed, fast=fast.setup.speed,
                   lindqvist=estimates(fast)["lindqvist"] / estimates(slow)["lindqvist"])
        for name, (a, b) in (("window", (start, end)), ("entry", (0.0, entry))):
            sel = both & (lo >= a - 1e-9) & (hi <= b + 1e-9)
            ratio = r_f[sel] / r_s[sel]
            row[name] = dict(span=(a, b), bins=int(sel.sum()),
                             mean=float(np.mean(ratio)) if len(ratio) else float("nan"),
                             low=float(np.min(ratio)) if len(ratio) else float("nan"),
                             high=float(np.max(ratio)) if len(ratio) else float("nan"))
        out.append(row)
    return out


def penetration(folders, results: Path = OUT, width: float = 0.2) -> list[Path]:
    """R against the stem's way into the ice for every completed run (``penetration.md``, ``.png``): whether
    R at one position depends on the speed, and whether it still climbs in the window."""
    from ...io.plots import plt, save_figure
    from ..studies import write_table

    points = [(cfg, read_timeseries(where / "timeseries.csv")) for cfg, where in completed_points(folders)]
    points.sort(key=lambda p: (p[0].setup.thickness, p[0].setup.speed))
    curves = [resistance_by_position(ser, cfg, width) for cfg, ser in points]
    n = max(len(m) for _, m in curves)
    rows = []
    for b in range(n):
        row = [f"{b * width:.2f}-{(b + 1) * width:.2f}"]
        for (cfg, _), (_, m) in zip(points, curves):
            lo, hi = (cfg.setup.speed * t - cfg.setup.start_gap for t in resistance_window(cfg))
            inside = lo - 1e-9 <= b * width and (b + 1) * width <= hi + 1e-9
            row.append("" if b >= len(m) or not np.isfinite(m[b]) else f"{m[b]:.4g}" + (" *" if inside else ""))
        rows.append(row)
    effects = speed_effect(points, width)
    tail = []
    for e in effects:
        for name, what in (("window", "inside both windows"), ("entry", "of the bow's way in")):
            w = e[name]
            tail.append(f"- H = {e['thickness'] * 1e3:g} mm, {what} (x_s = {w['span'][0]:.3g} to {w['span'][1]:.3g} m, "
                        f"{w['bins']} bins): R at V = {e['fast']:g} m/s over R at {e['slow']:g} m/s, bin by bin, "
                        f"mean {w['mean']:.3f}, from {w['low']:.3f} to {w['high']:.3f}; Lindqvist's ratio for "
                        f"these speeds {e['lindqvist']:.3f}")
    header = ["x_s [m]"] + [f"H {cfg.setup.thickness * 1e3:g} mm, V {cfg.setup.speed:g} m/s" for cfg, _ in points]
    results.mkdir(parents=True, exist_ok=True)
    md = write_table(
        results / "penetration.md", "icesph.cases.icebreaker.study",
        f"The ice resistance R [N] against x_s, how far the stem (at the waterline) has gone into the ice "
        f"(x_s = V t - start_gap), averaged over bins of {width:g} m; * marks the bins inside the run's "
        "resistance window. Compared at the same x_s, the runs differ by their speed alone.",
        header, rows, tail)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for (cfg, _), (edges, m) in zip(points, curves):
        mid = 0.5 * (edges[1:] + edges[:-1])
        style = "-" if cfg.setup.thickness == points[0][0].setup.thickness else "--"
        ax.plot(mid, m, style, marker="o", ms=3,
                label=f"H = {cfg.setup.thickness * 1e3:g} mm, V = {cfg.setup.speed:g} m/s")
    ax.axvline(points[0][0].setup.ship.bow_length, color="0.5", lw=0.8, label="the whole bow in the ice")
    ax.set_xlabel("stem's way into the ice x_s [m] (model scale)")
    ax.set_ylabel("ice resistance R [N] (model scale)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return [md, save_figure(fig, results / "penetration.png")]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m icesph.cases.icebreaker.study")
    parser.add_argument("study", choices=["resistance", "far-field", "penetration"])
    parser.add_argument("folders", nargs="+", help="sweep folders (icesph sweep --out)")
    parser.add_argument("--results", default=str(OUT))
    args = parser.parse_args(argv)
    if args.study == "resistance":
        for path in resistance_study(args.folders, Path(args.results)):
            print(path)
    elif args.study == "penetration":
        for path in penetration(args.folders, Path(args.results)):
            print(path)
    else:
        print(far_field(args.folders, Path(args.results)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
