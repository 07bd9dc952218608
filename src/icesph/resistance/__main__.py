"""``python -m icesph.resistance [--out FILE] [--friction MU] [--water-density RHO]``: the estimates table for the default hull in the
reference paper's two ice sets (:func:`icesph.resistance.estimates.paper_estimates`)."""


def main(argv=None) -> int:
    import argparse
    from pathlib import Path

    ap = argparse.ArgumentParser(prog="python -m icesph.resistance",
                                 description="Lindqvist and Riska for the default hull in the paper's two ice sets")
    ap.add_argument("--out", help="write the table (markdown) here as well as printing it")
    ap.add_argument("--friction", type=float, default=0.1, help="hull-ice friction coefficient mu [-]")
    ap.add_argument("--water-density", type=float, default=1000.0,
                    help="water density [kg/m^3] (default: the shipped icebreaker cases' model basin, 1000)")
    args = ap.parse_args(argv)
    from .estimates import paper_estimates

    lines, _ = paper_estimates(friction=args.friction, water_density=args.water_density)
    text = "\n".join([f"# produced by: python -m icesph.resistance --friction {args.friction} "
                      f"--water-density {args.water_density:g}"
                      + (f" --out {args.out}" if args.out else ""), ""] + lines) + "\n"
    print(text, end="")
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
