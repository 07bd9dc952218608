"""The ``icesph`` command line: ``run``, ``cases``, ``check``, ``sweep``, ``study``, ``hull``.

User errors (bad case files, bad overrides, unusable output folders, unstable runs) print one clear
message and exit with status 2 (1 for an unstable run), never a traceback.
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
from pathlib import Path

from . import __version__
from .errors import CaseError, InstabilityError, OutputError, RunInterrupted

__all__ = ["main"]


def _load(args):
    from .config import load_case

    overrides = list(args.set or [])
    given_as = [f"--set {item}" for item in overrides]  # an error in an override names it, not the case file
    if getattr(args, "end_time", None) is not None:
        overrides.append(f"time.end_time={args.end_time!r}")
        given_as.append(f"--end-time {args.end_time!r}")
    if getattr(args, "quick", False):
        from .cases.registry import CASES, quick_overrides

        if args.case not in CASES:
            raise CaseError(f"--quick needs a shipped case name, got {args.case!r}")
        quick = quick_overrides(args.case)
        overrides, given_as = quick + overrides, [f"--quick ({item})" for item in quick] + given_as
    return load_case(args.case, overrides, given_as)


def _cmd_run(args) -> int:
    from .run import run_case

    if args.resume:
        from .config import load_case

        out = Path(args.resume)
        if args.case or args.set or args.quick or args.out or args.overwrite:
            raise CaseError("--resume DIR continues the run in DIR with its own case.toml: give no case, "
                            "--set, --quick, --out or --overwrite with it (--end-time may extend the run)")
        if not (out / "case.toml").is_file():
            raise OutputError(f"--resume {out}: no case.toml there; is it an icesph output folder?")
        extra = [f"time.end_time={args.end_time!r}"] if args.end_time is not None else []
        cfg = load_case(out / "case.toml", extra, [f"--end-time {args.end_time!r}"] if extra else None)
        run_case(cfg, out, device=args.device, resume=True)
        return 0
    if not args.case:
        raise CaseError("icesph run: give a CASE (a shipped case name or a TOML file), or --resume DIR")
    cfg = _load(args)
    out = Path(args.out) if args.out else Path("runs") / cfg.case.name
    run_case(cfg, out, device=args.device, overwrite=args.overwrite)
    return 0


def _cmd_cases(args) -> int:
    from .cases.registry import CASES, case_path
    from .config import load_case

    for name in CASES:
        cfg = load_case(name)
        print(f"{name:<24} {cfg.case.description}")
        if args.verbose:
            print(f"{'':<24} {case_path(name)}")
    return 0


def _cmd_check(args) -> int:
    from .cases.common import format_checks
    from .run import run_case

    from .cases.registry import case_module

    if not args.run and not args.case:
        raise CaseError("check: give a case (a shipped name or a TOML file) or --run DIR")
    if args.run:
        # check a run that is already there (a long one, or one resumed): its own case.toml and time series
        from .config import load_case
        from .io.timeseries import read_timeseries

        out = Path(args.run)
        if not (out / "timeseries.csv").is_file() or not (out / "case.toml").is_file():
            raise CaseError(f"--run {out}: expected a run folder with case.toml and timeseries.csv")
        cfg = load_case(out / "case.toml")
        series = read_timeseries(out / "timeseries.csv")
    else:
        cfg = _load(args)
        out = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix=f"icesph-check-{cfg.case.name}-"))
        series = run_case(cfg, out, device=args.device, overwrite=args.overwrite).series
    module = case_module(cfg.setup.kind)
    checks = module.check(out, series, cfg)
    print(format_checks(checks))
    ok = all(c.passed or c.info for c in checks)
    print("PASS" if ok else "FAIL")
    if hasattr(module, "details"):  # figures a case reports beside its checks (not pass/fail)
        print()
        print("\n".join(module.details(out, series, cfg)))
    return 0 if ok else 1


def _cmd_sweep(args) -> int:
    from .sweep import collect_all, run_sweep

    if args.collect:
        if args.case or args.vary or args.set or args.shard or args.quick or args.end_time is not None:
            raise CaseError("--collect DIR tabulates the sweep in DIR: give no case, --vary, --set, --shard, "
                            "--quick or --end-time with it")
        for path in collect_all(args.collect):
            print(f"wrote {path}")
        return 0
    if not args.case or not args.out:
        raise CaseError("icesph sweep: give a CASE, one or more --vary key.path=v1,v2,... and --out DIR "
                        "(or --collect DIR)")
    shard = (0, 1)
    if args.shard:
        i, sep, n = args.shard.partition("/")
        try:
            shard = (int(i), int(n))
        except ValueError:
            raise CaseError(f"--shard {args.shard!r}: expected I/N, e.g. --shard 3/16") from None
        if not sep:
            raise CaseError(f"--shard {args.shard!r}: expected I/N, e.g. --shard 3/16")
    overrides = list(args.set or [])
    if args.end_time is not None:
        overrides.append(f"time.end_time={args.end_time!r}")
    if args.quick:
        from .cases.registry import CASES, quick_overrides

        if args.case not in CASES:
            raise CaseError(f"--quick needs a shipped case name, got {args.case!r}")
        overrides = quick_overrides(args.case) + overrides
    counts = run_sweep(args.case, args.vary or [], args.out, overrides=overrides, shard=shard, device=args.device)
    print("sweep: " + ", ".join(f"{v} {k}" for k, v in counts.items()) + f"; tabulate with icesph sweep --collect {args.out}")
    return 1 if counts["unstable"] else 0


def _cmd_study(args) -> int:
    from .cases.registry import CASES, study_module
    from .cases.studies import study_main

    if args.case not in CASES:
        raise CaseError(f"study {args.case!r}: not a shipped case (shipped: {', '.join(CASES)})")
    module = study_module(args.case)
    if module is None:  # the studies every case has
        return study_main(args.case, f"The studies of {args.case}.", [], args.args)
    return module.main(args.args, case=args.case)


def _cmd_hull(args) -> int:
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    from .bodies.hull import HullParameters, bow_angles, hull_mesh, hydrostatics, section_hydrostatics
    from .config.loader import apply_overrides, parse_table

    out = Path(args.out) if args.out else None
    if out is not None and out.suffix.lower() not in (".stl", ".obj", ".ply"):
        raise OutputError(f"--out {out}: expected a .stl, .obj or .ply file")
    stations = None
    if args.stations:
        try:
            stations = [float(v) for v in args.stations.split(",")]
        except ValueError:
            raise CaseError(f"--stations {args.stations!r}: expected distances aft of the stem [m], e.g. 0,0.2,0.8") from None
        if any(v < 0 for v in stations):
            raise CaseError(f"--stations {args.stations!r}: expected distances >= 0 aft of the stem [m]")
    p = parse_table(HullParameters, apply_overrides({}, list(args.set or [])), "hull")
    if stations is not None and max(stations) > p.bow_length:
        raise CaseError(f"--stations {args.stations!r}: expected distances up to bow_length ({p.bow_length!r} m)")
    mesh = hull_mesh(p)
    if out is not None:
        try:
            out.parent.mkdir(parents=True, exist_ok=True)
            mesh.export(out)
        except OSError as e:
            raise OutputError(f"--out {out}: cannot be written: {e}") from None
    h = hydrostatics(mesh, p.draft)
    v_sec, lcb_sec = section_hydrostatics(p)
    console = Console(width=100)
    t = Table(title="hull parameters (x forward, y to port, z up; keel z = 0, midship x = 0)")
    for c in ("key", "value", "unit"):
        t.add_column(c)
    for key, value in p.model_dump().items():
        if key != "type":
            t.add_row(key, f"{value:.6g}", "deg" if key.endswith("_deg") else ("-" if key == "straight_entrance" else "m"))
    t.add_row("stern_length (derived)", f"{p.stern_length:.6g}", "m")
    t.add_row("flare_angle_deg (derived)", f"{p.flare_angle_deg:.4f}", "deg")
    console.print(t)
    t = Table(title=f"hydrostatics at the draft z = {p.draft:g} m (mesh: {len(mesh.faces)} triangles)")
    for c in ("quantity", "mesh", "sections (quadrature)", "unit"):
        t.add_column(c)
    t.add_row("displaced volume", f"{h.volume:.6g}", f"{v_sec:.6g}", "m^3")
    t.add_row("waterplane area", f"{h.waterplane_area:.6g}", "", "m^2")
    t.add_row("wetted surface", f"{h.wetted_surface:.6g}", "", "m^2")
    t.add_row("centre of buoyancy x", f"{h.centre_of_buoyancy[0]:.6g}", f"{lcb_sec:.6g}", "m")
    t.add_row("centre of buoyancy z", f"{h.centre_of_buoyancy[2]:.6g}", "", "m")
    t.add_row("waterline length", f"{h.waterline_length:.6g}", "", "m")
    t.add_row("block coefficient", f"{h.block_coefficient:.4f}", "", "-")
    console.print(t)
    t = Table(title="angles on the mesh along the port bow waterline (psi: the normal from vertical)")
    for c in ("station aft of stem [m]", "x [m]", "y [m]", "alpha [deg]", "phi [deg]", "psi [deg]",
              "atan(tan phi/sin alpha) [deg]"):
        t.add_column(escape(c), justify="right")
    for a in bow_angles(mesh, stations, draft=p.draft):
        formula = math.degrees(math.atan2(math.tan(math.radians(a.phi_deg)), math.sin(math.radians(a.alpha_deg))))
        t.add_row(f"{a.station:.4f}", f"{a.x:.4f}", f"{a.half_breadth:.4f}", f"{a.alpha_deg:.2f}", f"{a.phi_deg:.2f}",
                  f"{a.psi_deg:.2f}", f"{formula:.2f}")
    console.print(t)
    if args.plot:
        from .bodies.hull import plot_lines

        try:
            Path(args.plot).parent.mkdir(parents=True, exist_ok=True)
            plot_lines(mesh, p.draft, args.plot)
        except OSError as e:
            raise OutputError(f"--plot {args.plot}: cannot be written: {e}") from None
        console.print(f"wrote {args.plot}")
    if out is not None:
        console.print(f"wrote {out}")
    return 0


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="icesph", description="SPH for sea ice failure and ice loads.")
    p.add_argument("--version", action="version", version=f"icesph {__version__}")
    sub = p.add_subparsers(dest="command", required=True)

    def common(sp, optional_case=False):
        sp.add_argument("case", nargs="?" if optional_case else None,
                        help="a shipped case name (see `icesph cases`) or a path to a TOML case file")
        sp.add_argument("--out", help="output folder (default: runs/<case name>)")
        sp.add_argument("--device", default="cpu", help="cpu, cuda or cuda:N (default: cpu)")
        sp.add_argument("--end-time", type=float, help="override time.end_time [s]")
        sp.add_argument("--set", action="append", metavar="KEY=VALUE",
                        help="override any case key, e.g. --set numerics.spacing=0.004 (repeatable)")
        sp.add_argument("--overwrite", action="store_true", help="replace a run already in the output folder")
        sp.add_argument("--quick", action="store_true", help="the case's quick variant (as in the test suite)")

    run = sub.add_parser("run", help="run a case, or resume one")
    common(run, optional_case=True)
    run.add_argument("--resume", metavar="DIR", help="continue the run in DIR from its newest checkpoint (one stopped before "
                                                    "its first starts again from the beginning)")
    c = sub.add_parser("cases", help="list the shipped cases")
    c.add_argument("-v", "--verbose", action="store_true")
    chk = sub.add_parser("check", help="run a case (or take a finished run) and print its validation metrics")
    common(chk, optional_case=True)
    chk.add_argument("--run", metavar="DIR", help="check the run already in DIR instead of running the case")
    sw = sub.add_parser("sweep", help="run a case over a grid of key values (spread over jobs with --shard), "
                                      "or tabulate one (--collect)")
    sw.add_argument("case", nargs="?", help="a shipped case name (see `icesph cases`) or a path to a TOML case file")
    sw.add_argument("--out", help="the sweep's folder: sweep.json, point_0000/, point_0001/, ...")
    sw.add_argument("--device", default="cpu", help="cpu, cuda or cuda:N (default: cpu)")
    sw.add_argument("--end-time", type=float, help="override time.end_time [s] at every point")
    sw.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a case key at every point")
    sw.add_argument("--quick", action="store_true", help="the case's quick variant (as in the test suite)")
    sw.add_argument("--vary", action="append", metavar="KEY=V1,V2,...",
                    help="a key and its values (TOML syntax); several --vary make a grid")
    sw.add_argument("--shard", metavar="I/N", help="run only the points with index I modulo N (a job array)")
    sw.add_argument("--collect", metavar="DIR", nargs="+",
                    help="write DIR/sweep.csv: each point's values, status and check; with several DIRs (e.g. one "
                         "speed sweep per ice thickness) a case's own table and plot of them all, in the first")
    st = sub.add_parser("study", help="run a case's study: the runs behind a result table of the validation pages, "
                                      "and the table", description="icesph study CASE NAME [options]: "
                                      "`icesph study CASE --help` lists the case's studies")
    st.add_argument("case", help="a shipped case name (see `icesph cases`)")
    st.add_argument("args", nargs=argparse.REMAINDER, metavar="NAME [options]", help="the study and its options")
    hl = sub.add_parser("hull", help="the parametric icebreaker hull: write its mesh, print its hydrostatics and "
                                     "the angles it has along the bow waterline")
    hl.add_argument("--set", action="append", metavar="KEY=VALUE",
                    help="a hull key, e.g. --set stem_angle_deg=22 (repeatable; keys in docs/hull.md)")
    hl.add_argument("--out", help="the mesh file to write: .stl (ParaView opens it), .obj or .ply")
    hl.add_argument("--plot", metavar="PNG", help="also draw the hull's lines (profile, plan, body plan) to PNG")
    hl.add_argument("--stations", metavar="S1,S2,...",
                    help="distances aft of the waterline stem [m] at which to measure the angles")
    return p


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    handler = {"run": _cmd_run, "cases": _cmd_cases, "check": _cmd_check, "sweep": _cmd_sweep,
               "study": _cmd_study, "hull": _cmd_hull}[args.command]
    try:
        return handler(args)
    except (CaseError, OutputError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except ValueError as e:  # e.g. an unavailable device
        print(f"error: {e}", file=sys.stderr)
        return 2
    except InstabilityError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    except RunInterrupted as e:
        print(f"stopped: {e}", file=sys.stderr)
        return 130
    except KeyboardInterrupt:
        print("interrupted; the output written so far is kept", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
