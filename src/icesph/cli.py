"""The ``icesph`` command line: ``run``, ``cases``, ``check``, ``sweep``.

User errors (bad case files, bad overrides, unusable output folders, unstable runs) print one clear
message and exit with status 2 (1 for an unstable run), never a traceback.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

from . import __version__
from .errors import CaseError, InstabilityError, OutputError, RunInterrupted

__all__ = ["main"]


def _load(args):
    from .config import load_case

    overrides = list(args.set or [])
    if getattr(args, "end_time", None) is not None:
        overrides.append(f"time.end_time={args.end_time!r}")
    if getattr(args, "quick", False):
        from .cases.registry import CASES, case_module

        if args.case not in CASES:
            raise CaseError(f"--quick needs a shipped case name, got {args.case!r}")
        overrides = list(case_module(args.case).QUICK) + overrides
    return load_case(args.case, overrides)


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
        cfg = load_case(out / "case.toml", extra)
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
    from .sweep import collect, run_sweep

    if args.collect:
        if args.case or args.vary or args.set or args.shard or args.quick or args.end_time is not None:
            raise CaseError("--collect DIR tabulates the sweep in DIR: give no case, --vary, --set, --shard, "
                            "--quick or --end-time with it")
        path = collect(args.collect)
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
        from .cases.registry import CASES, case_module

        if args.case not in CASES:
            raise CaseError(f"--quick needs a shipped case name, got {args.case!r}")
        overrides = list(case_module(args.case).QUICK) + overrides
    counts = run_sweep(args.case, args.vary or [], args.out, overrides=overrides, shard=shard, device=args.device)
    print("sweep: " + ", ".join(f"{v} {k}" for k, v in counts.items()) + f"; tabulate with icesph sweep --collect {args.out}")
    return 1 if counts["unstable"] else 0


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
    run.add_argument("--resume", metavar="DIR", help="continue the run in DIR from its newest checkpoint")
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
    sw.add_argument("--collect", metavar="DIR", help="write DIR/sweep.csv: each point's values, status and check")
    return p


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    handler = {"run": _cmd_run, "cases": _cmd_cases, "check": _cmd_check, "sweep": _cmd_sweep}[args.command]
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
