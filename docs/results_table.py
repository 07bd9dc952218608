#!/usr/bin/env python3
"""The results table of README.md and docs/validation/index.md, built from the committed result files.

Both files carry the same table between the lines ``<!-- results-table:begin -->`` and
``<!-- results-table:end -->``. This script writes it there; nobody types it, and
``tests/test_results_table.py`` fails when either file holds anything else.

    python docs/results_table.py            # write the table into both files
    python docs/results_table.py --check    # exit 1 (and say which) if a file's table is not what the files give
    python docs/results_table.py --print    # print the table as README.md would hold it

Every row is one entry of ``ROWS`` (at the end of this file): the case, its page, the reference it is held
against, what is measured, the result file(s) the figure is read from, and a *reader* that turns the texts
of those files into the figure shown, the target and the verdict. The verdicts:

* ``pass``: the case's own check, as the result file records it, printed PASS for every figure of the row;
* ``short``: the recorded check printed FAIL for one of them, or the figure lies outside the row's target;
* ``met``: the file records the figure but no verdict of its own (a study, a benchmark), and the figure lies
  inside the target the row states.

So nothing is marked ``pass`` on this script's judgement: only a PASS in a result file gives it.

Adding a case is one entry in ``ROWS``. For a case whose check writes an ``icesph check`` table
(``check.txt``), name the metric(s) as the table prints them::

    Row("Hydrostatic tank", "docs/validation/hydrostatic-tank.md", "hydrostatic pressure rho g d",
        "pressure at the bottom", ("docs/results/hydrostatic-tank/check.txt",),
        check_txt("bottom pressure [Pa]", show=lambda r: f"{r.measured:.4g} Pa ({pct(r.rel)})")),

``check_md`` reads the same metric from several ``check.md`` tables (one per run of a sweep), and ``study``
takes any function of the files' texts with the target it is held to (use ``md_rows`` and ``find`` to get at
a table or a sentence). Then run ``python docs/results_table.py`` and commit the two files with the row.

Plain Python (standard library only), so it runs without the solver installed.
"""
from __future__ import annotations

import argparse
import json
import os
import re
import sys
import textwrap
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, NamedTuple

ROOT = Path(__file__).resolve().parent.parent
BEGIN = "<!-- results-table:begin -->"
END = "<!-- results-table:end -->"
TARGETS = ("README.md", "docs/validation/index.md")
VERDICTS = ("pass", "short", "met")


@dataclass(frozen=True)
class Figure:
    measured: str
    target: str
    verdict: str  # one of VERDICTS


Reader = Callable[[list[str]], Figure]  # the texts of the row's sources, in the order the row names them


@dataclass(frozen=True)
class Row:
    case: str
    page: str  # the case's page, from the repository root
    reference: str
    what: str
    sources: tuple[str, ...]  # result files, from the repository root
    read: Reader


class CheckLine(NamedTuple):
    """One line of a check's table: the metric, its figure and reference, the criterion and PASS/FAIL."""

    metric: str
    measured: float
    reference: float
    criterion: str
    result: str

    @property
    def ratio(self) -> float:
        return self.measured / self.reference

    @property
    def rel(self) -> float:
        return self.measured / self.reference - 1.0


class ResultFileError(ValueError):
    """A result file does not hold what its row expects."""


# --- parsing ------------------------------------------------------------------------------------------------

_CHECK_TXT = re.compile(r"^\s*(?P<metric>.+?\])\s+(?P<measured>\S+)\s+(?P<reference>\S+)\s+(?P<criterion>.+?)"
                        r"\s+(?P<result>PASS|FAIL|info)\s*$")
_CELL = re.compile(r"(?<=\s)\|(?=\s)")


def _cells(line: str) -> list[str]:
    """The cells of a Markdown table row. Cells are split only at a '|' with blanks on both sides, so that a
    criterion such as '|.| < 0.1' stays one cell; bold marks are dropped."""
    return [c.strip().strip("*").strip() for c in _CELL.split(f" {line.strip()} ")[1:-1]]


def check_txt_line(text: str, metric: str) -> CheckLine:
    """The line of an ``icesph check`` table (check.txt) whose metric is ``metric``."""
    for line in text.splitlines():
        m = _CHECK_TXT.match(line)
        if m and m["metric"].strip() == metric:
            return CheckLine(metric, float(m["measured"]), float(m["reference"]), m["criterion"], m["result"])
    raise ResultFileError(f"no check line {metric!r}")


def md_rows(text: str, first_header: str) -> list[dict[str, str]]:
    """The rows of the Markdown table whose first header cell is ``first_header``, as header -> cell."""
    lines = text.splitlines()
    for k, line in enumerate(lines):
        if line.startswith("|") and _cells(line)[:1] == [first_header]:
            header = _cells(line)
            rows = []
            for body in lines[k + 2:]:
                if not body.startswith("|"):
                    break
                cells = _cells(body)
                if len(cells) != len(header):
                    raise ResultFileError(f"a row of the table {first_header!r} has {len(cells)} cells, "
                                          f"its header {len(header)}")
                rows.append(dict(zip(header, cells)))
            if not rows:
                raise ResultFileError(f"the table {first_header!r} has no rows")
            return rows
    raise ResultFileError(f"no table whose first column is {first_header!r}")


def check_md_line(text: str, metric: str) -> CheckLine:
    """The row of a check.md table (``| check | measured | reference | criterion | pass |``) for ``metric``."""
    for r in md_rows(text, "check"):
        if r["check"] == metric:
            return CheckLine(metric, float(r["measured"]), float(r["reference"]), r["criterion"], r["pass"])
    raise ResultFileError(f"no check row {metric!r}")


def find(pattern: str, text: str) -> re.Match:
    """The first match of ``pattern`` in ``text``; a missing sentence is an error, not an empty cell."""
    m = re.search(pattern, text, re.MULTILINE)
    if not m:
        raise ResultFileError(f"no text matching {pattern!r}")
    return m


def pct(x: float) -> str:
    """A relative difference as a signed percentage with three significant digits: +1.01%, -5.05%."""
    return f"{100.0 * x:+.3g}%"


# --- readers ------------------------------------------------------------------------------------------------

def check_txt(*metrics: str, show: Callable[..., str], target: str | None = None) -> Reader:
    """The named metrics of the row's one ``icesph check`` table (check.txt). ``show`` gets their CheckLines
    in order; the target is the check's own criterion unless given. pass only if each printed PASS."""

    def read(texts: list[str]) -> Figure:
        lines = [check_txt_line(texts[0], m) for m in metrics]
        ok = all(c.result == "PASS" for c in lines)
        return Figure(show(*lines), target or lines[0].criterion, "pass" if ok else "short")

    return read


def check_md(metric: str, show: Callable[[list[CheckLine]], str], target: str | None = None) -> Reader:
    """One metric of each of the row's check.md tables (a sweep's runs). ``show`` gets the list of
    CheckLines; pass only if every run printed PASS."""

    def read(texts: list[str]) -> Figure:
        lines = [check_md_line(t, metric) for t in texts]
        ok = all(c.result == "PASS" for c in lines)
        return Figure(show(lines), target or lines[0].criterion, "pass" if ok else "short")

    return read


def study(value: Callable[[list[str]], object], show: Callable[[object], str],
          target: str | Callable[[object], str], within: Callable[[object], bool]) -> Reader:
    """A figure that a study or a benchmark wrote without a verdict: ``value`` reads it from the texts,
    ``within`` says whether it meets ``target`` (a text, or a function of the value where the target is
    read from the files too). met or short, never pass."""

    def read(texts: list[str]) -> Figure:
        v = value(texts)
        return Figure(show(v), target if isinstance(target, str) else target(v), "met" if within(v) else "short")

    return read


def mutations() -> Reader:
    """The mutation check's table: pass if the file records every mutation caught and no survivor."""

    def read(texts: list[str]) -> Figure:
        rows = md_rows(texts[0], "mutation")
        caught = sum(r["result"] == "caught" for r in rows)
        none_survived = find(r"^Survivors: (.*)$", texts[0])[1].strip(" .") == "none"
        ok = caught == len(rows) and none_survived
        return Figure(f"{caught} of {len(rows)} caught", "every mutation caught", "pass" if ok else "short")

    return read


# --- readers particular to one row ---------------------------------------------------------------------------

def _strip_l2(texts: list[str]) -> tuple[str, float]:
    finest = md_rows(texts[0], "dx [m]")[-1]
    return finest["particles through H x across"], float(finest["L2 over two periods"])


def _bearings(texts: list[str]) -> tuple[float, float]:
    m = find(r"Mesh against built-in: slope ([-+][\d.]+)%, peak ([-+][\d.]+)%", texts[0])
    return float(m[1]) / 100.0, float(m[2]) / 100.0


def _speed_trend(texts: list[str]) -> list[tuple[str, str, str, float, float]]:
    """R at the fastest speed over R at the slowest at the same stem position, inside both windows, per
    thickness (penetration.md), with Lindqvist's ratio; the speeds in knots from resistance.md."""
    knots = {r["V [m/s]"]: r["V full [kn]"] for r in md_rows(texts[1], "H [m]")}
    out = []
    for m in re.finditer(r"^- H = (\d+) mm, inside both windows [^:]*: R at V = ([\d.]+) m/s over R at ([\d.]+) "
                         r"m/s, bin by bin, mean ([\d.]+),.*Lindqvist's ratio for these speeds ([\d.]+)$",
                         texts[0], re.MULTILINE):
        out.append((m[1], knots[m[3]], knots[m[2]], float(m[4]), float(m[5])))
    if not out:
        raise ResultFileError("no 'inside both windows' ratio in penetration.md")
    return out


def _rise_within_aim(trend) -> bool:
    # no check grades the trend; the aim the icebreaker's check sets for R (0.67 to 1.5 x Lindqvist) is
    # applied to R's rise with the speed
    return all(0.67 <= (r - 1.0) / (lq - 1.0) <= 1.5 for _, _, _, r, lq in trend)


def _peers(texts: list[str]) -> float:
    return float(find(r"icesph is \*\*([\d.]+) times\*\*", texts[0])[1])


def _dambreak(texts: list[str]) -> tuple[float, str, str]:
    """PySPH's wall time over icesph's, and each code's worst front error, from benchmarks/results/dambreak.md."""
    ratio = float(find(r"PySPH's wall time over icesph's: \*\*([\d.]+)\*\*", texts[0])[1])
    rows = {r["code"]: r for r in md_rows(texts[0], "code")}
    return ratio, rows["icesph"]["front vs Koshizuka & Oka, worst"], rows["PySPH 1.0b2"]["front vs Koshizuka & Oka, worst"]


def _coarse_water_wave(texts: list[str]) -> list[tuple[str, float]]:
    """(H / dx, period's error) of the 1 m flexural-wave tank with the water at twice the ice's spacing and
    nothing else changed, from docs/results/flexural_wave_resolution.md."""
    return [(r["H / dx"], float(r["error"].rstrip("%")) / 100.0) for r in md_rows(texts[0], "L [m]")
            if r["L [m]"] == "1" and r["water's dx / ice's"] == "2" and r["other"] == "-"]


def _length(length: float, ref: float) -> str:
    return "no break in the run" if length != length else f"{length:.4g} m ({pct(length / ref - 1.0)})"


def _slope_on_water(texts: list[str]) -> tuple[float, float, float, float, float]:
    """(mean load per breaking cycle on water as particles, Croasdale's H_B, the same mean on buoyancy alone,
    breaking events on water, pieces at the end) from docs/results/sloping_structure_on_water.md and
    docs/results/sloping_structure.md (the whole 14 s runs)."""
    wet = md_rows(texts[0], "case")[0]
    dry = next(r for r in md_rows(texts[1], "case") if r["case"] == "sloping-structure")
    return (float(wet["mean cycle load H [N/m]"]), float(wet["Croasdale H_B [N/m]"]),
            float(dry["mean cycle load H [N/m]"]), float(wet["breaking events"]), float(wet["pieces at the end"]))


def _slope_water(texts: list[str]) -> tuple[float, float, float, float, float, str, str]:
    """(first breaking length with water as particles at the shallower depth, the same at the deeper one,
    on buoyancy alone, the model test's, the most leaks at the end of a water run, the two depths) from
    docs/results/sloping_structure_water.md."""
    rows = md_rows(texts[0], "water")
    dry = next(r for r in rows if r["water"].startswith("buoyancy"))
    wet = sorted((r for r in rows if r["water"] == "particles"), key=lambda r: float(r["depth [m]"]))
    leaks = max(float(r["leaks at the end (this version's count)"]) for r in wet)
    return (float(wet[0]["breaking length [m]"]), float(wet[-1]["breaking length [m]"]),
            float(dry["breaking length [m]"]), float(dry["model test [m]"]), leaks, wet[0]["depth [m]"],
            wet[-1]["depth [m]"])


def _icebreaker_water(texts: list[str]) -> tuple:
    """The ranges over the reduced icebreakers and precisions of the particles, the step time and the wall
    time per simulated second with the ice sub-stepped (water.ice_substeps = "auto"), with water as particles
    over without, from benchmarks/results/icebreaker_water.md; and, last, whether each row's sub-stepped time
    ratio is at most its own particles' ratio (the aim, row by row: a water particle no dearer than an ice
    one), from the unrounded figures of icebreaker_water.json."""
    text = texts[0]
    start = text.find("| case | precision | particles, water over dry")
    if start < 0:
        raise ResultFileError("no table of water over dry in icebreaker_water.md")
    ratios = md_rows(text[start:], "case")
    parts = [float(r["particles, water over dry"]) for r in ratios]
    steps = [float(r["step time, water over dry"]) for r in ratios]
    sub = [float(r["the same, ice sub-stepped"]) for r in ratios]

    def per_second(m):
        return m["wall_seconds"] / m["steps"] / m["dt"]

    rows = json.loads(texts[1])["rows"]
    each = all(per_second(r["substepped"]) / per_second(r["dry"]) <= r["water"]["particles"] / r["dry"]["particles"]
               for r in rows)
    return min(parts), max(parts), min(steps), max(steps), min(sub), max(sub), each


def _memory(texts: list[str]) -> tuple[float, float]:
    total = next(r for r in md_rows(texts[0], "") if r[""] == "total")
    return float(total["cells, float32 [B/particle]"]), float(total["list, float32 [B/particle]"])


ICEBREAKER_60MM = tuple(f"docs/results/icebreaker/icebreaker-reduced-60mm_v{v}/check.md"
                        for v in ("0.115", "0.23", "0.345", "0.46", "0.575"))
ICEBREAKER_40MM = tuple(f"docs/results/icebreaker/icebreaker-reduced_v{v}/check.md"
                        for v in ("0.23", "0.345", "0.46", "0.575"))
_V = "docs/validation/"

# --- the table -----------------------------------------------------------------------------------------------

ROWS: list[Row] = [
    Row("Oscillating plate", _V + "oscillating-plate.md", "thin-plate theory", "period of the tip's swing",
        ("docs/results/oscillating-plate/check.txt",),
        check_txt("period of tip_y [s]", show=lambda r: f"{r.measured:.4g} s ({pct(r.rel)})")),
    Row("Cantilever", _V + "cantilever.md", "Timoshenko beam, modal solution", "L2 error of the tip, 2 periods",
        ("docs/results/cantilever/check.txt",),
        check_txt("L2 error of tip_y, 2 periods [-]", show=lambda r: f"{r.measured:.3g}")),
    Row("Three-point bending", _V + "three-point-bending.md", "Timoshenko beam", "initial slope of load on deflection",
        ("docs/results/three-point-bending/check.txt",),
        check_txt("initial slope dF/d(delta) [N/m^2]", show=lambda r: f"{r.ratio:.3f} x Timoshenko")),
    Row("Three-point bending", _V + "three-point-bending.md", "tensile strength at the bottom row",
        "peak flexural stress", ("docs/results/three-point-bending/check.txt",),
        check_txt("peak flexural stress [Pa]",
                  show=lambda r: f"{r.measured / 1e6:.3g} MPa = {r.ratio:.2f} x {r.reference / 1e6:.3g} MPa")),
    Row("Three-point bending", _V + "three-point-bending.md", "the test (paper's Fig. 7)",
        "where the crack starts; pieces", ("docs/results/three-point-bending/check.txt",),
        check_txt("crack start: |x0 - midspan| [m]", "crack start: height y0 [m]", "pieces at the end [-]",
                  show=lambda x, y, n: f"{x.measured:g} m from midspan, {y.measured * 1e3:.3g} mm up; "
                                       f"{n.measured:g} pieces",
                  target="within 3 dx of midspan, below 2 dx; 2 pieces")),
    Row("Floating beam", _V + "floating-beam.md", "Timoshenko beam on a Winkler foundation",
        "deflection at 0, l_c, 2 l_c", ("docs/results/floating-beam/check.txt",),
        check_txt("deflection at x = 0 l_c [m]", "deflection at x = 1 l_c [m]", "deflection at x = 2 l_c [m]",
                  show=lambda *r: ", ".join(pct(c.rel) for c in r), target="within 5% at each point")),
    Row("Sloping structure, 61 MPa", _V + "sloping-structure.md", "model test (Lu et al. 2013)",
        "first breaking length; crack from the face", ("docs/results/sloping-structure/check.txt",),
        check_txt("first breaking length [m]", "first crack from the face [m]",
                  show=lambda a, b: f"{a.measured:.4g} m ({pct(a.rel)}); {b.measured:.3g} m ({pct(b.rel)})")),
    Row("Sloping structure, 61 MPa", _V + "sloping-structure.md", "model test", "breaking events; pieces",
        ("docs/results/sloping-structure/check.txt",),
        check_txt("breaking events [-]", "broken pieces at the end [-]",
                  show=lambda e, p: f"{e.measured:g} events, {p.measured:g} pieces", target="2 or more of each")),
    Row("Sloping structure, 61 MPa", _V + "sloping-structure.md", "Croasdale's breaking load H_B",
        "mean load per breaking cycle", ("docs/results/sloping-structure/check.txt",),
        check_txt("mean cycle load H [N/m]", show=lambda r: f"{r.measured:.3g} N/m = {r.ratio:.2f} x H_B")),
    Row("Sloping structure, 61 MPa", _V + "sloping-structure.md", "Croasdale's breaking load H_B",
        "peak load of the first cycle", ("docs/results/sloping-structure/check.txt",),
        check_txt("first-cycle peak load H [N/m]", show=lambda r: f"{r.measured:.4g} N/m = {r.ratio:.2f} x H_B")),
    Row("Sloping structure, 31 MPa", _V + "sloping-structure.md", "Croasdale's breaking load H_B",
        "mean load per breaking cycle", ("docs/results/sloping-structure-31mpa/check.txt",),
        check_txt("mean cycle load H [N/m]", show=lambda r: f"{r.measured:.3g} N/m = {r.ratio:.2f} x H_B")),
    Row("Sloping structure on water, 61 MPa", _V + "sloping-structure.md", "model test (Lu et al. 2013)",
        "first breaking length, water as particles (buoyancy alone beside it); leaks",
        ("docs/results/sloping_structure_water.md",),
        study(_slope_water, show=lambda v: f"{v[5]} m deep: {_length(v[0], v[3])}; {v[6]} m deep: {_length(v[1], v[3])}; "
                                          f"buoyancy {v[2]:.4g} m; {v[4]:g} leaks at the end",
              target="within 17% of 0.253 m; no leak",
              within=lambda v: abs(v[0] / v[3] - 1.0) < 0.174 and abs(v[1] / v[3] - 1.0) < 0.174 and v[4] == 0)),
    Row("Sloping structure on water, 61 MPa", _V + "sloping-structure.md", "Croasdale's breaking load H_B",
        "mean load per breaking cycle over 14 s, water as particles 0.6 m deep, the ice sub-stepped (buoyancy "
        "alone beside it)", ("docs/results/sloping_structure_on_water.md", "docs/results/sloping_structure.md"),
        study(_slope_on_water, show=lambda v: f"{v[0]:.3g} N/m = {v[0] / v[1]:.2f} x H_B over {v[3]:g} breaking "
                                              f"event(s); buoyancy {v[2]:.3g} N/m = {v[2] / v[1]:.2f} x H_B",
              target="within x2 of H_B over 2 or more breaking events (the buoyancy case's checks)",
              within=lambda v: 0.5 <= v[0] / v[1] <= 2.0 and v[3] >= 2)),
    Row("3D floating plate", _V + "3d.md", "Mindlin plate on a Winkler foundation", "deflection at 0, l, 2l",
        ("docs/results/floating-plate/check.txt",),
        check_txt("w(0) against Mindlin plate [m]", "w(l) against Mindlin plate [m]",
                  "w(2l) against Mindlin plate [m]",
                  show=lambda *r: ", ".join(pct(c.rel) for c in r), target="within 5% at each point")),
    Row("3D cantilever strip", _V + "3d.md", "Timoshenko beam, plane stress", "L2 error of the tip, 2 periods",
        ("docs/results/cantilever_strip.md",),
        study(_strip_l2, show=lambda v: f"{v[1]:.3g} at {v[0]} particles", target="<= 0.03 (the 2D check's)",
              within=lambda v: v[1] <= 0.03)),
    Row("3D bend, meshed bearings", _V + "3d.md", "the same bend, built-in bearings", "initial slope; peak stress",
        ("docs/results/bend_3d_bearings.md",),
        study(_bearings, show=lambda v: f"{pct(v[0])}; {pct(v[1])}", target="within 2% each",
              within=lambda v: max(abs(v[0]), abs(v[1])) <= 0.02)),
    Row("Icebreaker, 60 mm, reduced", _V + "icebreaker.md", "Lindqvist (1989)", "ice resistance R, 1 to 5 kn",
        ICEBREAKER_60MM,
        check_md("mean resistance R [N]",
                 show=lambda rs: f"{min(r.ratio for r in rs):.2f} to {max(r.ratio for r in rs):.2f} x Lindqvist")),
    Row("Icebreaker, 40 mm, reduced", _V + "icebreaker.md", "Lindqvist (1989)", "ice resistance R, 2 to 5 kn",
        ICEBREAKER_40MM,
        check_md("mean resistance R [N]",
                 show=lambda rs: f"{min(r.ratio for r in rs):.2f} to {max(r.ratio for r in rs):.2f} x Lindqvist")),
    Row("Icebreaker, both", _V + "icebreaker.md", "-", "R settled over its window",
        ICEBREAKER_60MM + ICEBREAKER_40MM,
        check_md("change of R across the window / R [-]",
                 show=lambda rs: f"{sum(r.result == 'PASS' for r in rs)} of {len(rs)} runs",
                 target="change < 10% in every run")),
    Row("Icebreaker, both", _V + "icebreaker.md", "Lindqvist (1989)", "rise of R with the speed, same stem position",
        ("docs/results/icebreaker/penetration.md", "docs/results/icebreaker/resistance.md"),
        study(_speed_trend,
              show=lambda t: "; ".join(f"{h} mm, {a} to {b} kn: {pct(r - 1)}" for h, a, b, r, _ in t),
              target=lambda t: "Lindqvist's rise (" + "; ".join(pct(lq - 1) for *_, lq in t) + ") x 0.67 to 1.5",
              within=_rise_within_aim)),
    Row("Hydrostatic tank", _V + "water.md", "rho g d; 1e-3 sqrt(g d)", "bottom pressure; largest speed",
        ("docs/results/hydrostatic-tank/check.txt",),
        check_txt("bottom pressure [Pa]", "largest speed, 2nd half [m/s]",
                  show=lambda p, v: f"{pct(p.rel)}; {v.measured:.2g} m/s",
                  target="within 1%; 1e-3 sqrt(g d) after settling")),
    Row("Hydrostatic tank, 3D", _V + "water.md", "rho g d; 1e-3 sqrt(g d)", "bottom pressure; largest speed",
        ("docs/results/hydrostatic-tank-3d/check.txt",),
        check_txt("bottom pressure [Pa]", "largest speed, 2nd half [m/s]",
                  show=lambda p, v: f"{pct(p.rel)}; {v.measured:.2g} m/s",
                  target="within 1%; 1e-3 sqrt(g d) after settling")),
    Row("Dam break", _V + "water.md", "experiment (Koshizuka & Oka 1996)", "front up to the far wall, worst point",
        ("docs/results/dam-break/check.txt",),
        check_txt("front at its worst point [z/L]", show=lambda r: f"{r.measured:.3g} L ({pct(r.rel)})",
                  target="within 5%")),
    Row("Added mass, floe", _V + "water.md", "impulsive potential flow", "added mass; floe and added mass",
        ("docs/results/added-mass/check.txt",),
        check_txt("added mass from the water's force [kg/m]", "floe + added mass from its motion [kg/m]",
                  show=lambda a, b: f"{pct(a.rel)}; {pct(b.rel)}", target="within 5% each")),
    Row("Added mass, plate", _V + "water.md", "impulsive potential flow", "added mass of a plate under water",
        ("docs/results/added-mass-plate/check.txt",),
        check_txt("added mass from the water's force [kg/m]", show=lambda a: f"{pct(a.rel)}",
                  target="within 5%")),
    Row("Floating beam on water", _V + "water.md", "the buoyancy model's beam at the same spacing",
        "deflection at 0, l_c, 2 l_c", ("docs/results/floating-beam-water/check.txt",),
        check_txt("buoyancy model, this spacing, at 0 l_c [m]", "buoyancy model, this spacing, at 1 l_c [m]",
                  "buoyancy model, this spacing, at 2 l_c [m]",
                  show=lambda *r: ", ".join(pct(c.rel) for c in r), target="within 2% at each point")),
    Row("Flexural-gravity wave", _V + "water.md", "thin plate on water of finite depth",
        "first standing mode's period under the sheet", ("docs/results/flexural-wave/check.txt",),
        check_txt("first mode's period [s]", show=lambda r: f"{r.measured:.4g} s ({pct(r.rel)})",
                  target="within 3%")),
    Row("Flexural-gravity wave, water twice as coarse", _V + "water.md", "thin plate on water of finite depth",
        "first mode's period, ice at H/4 and H/8", ("docs/results/flexural_wave_resolution.md",),
        study(_coarse_water_wave, show=lambda v: ", ".join(f"H/{n}: {pct(e)}" for n, e in v), target="within 3%",
              within=lambda v: bool(v) and all(abs(e) <= 0.03 for _, e in v))),
    Row("Moving load on floating ice", _V + "water.md", "plate on water of finite depth, its inertia in",
        "rise of the deflection at 0.5 c_min over rest", ("docs/results/moving-load/check.txt",),
        check_txt("over the deflection at rest, same run [-]",
                  show=lambda a: f"{a.measured:.3f} against {a.reference:.3f} ({pct(a.rel)})", target="within 5%")),
    Row("Moving load on floating ice", _V + "water.md", "plate on water of finite depth, its inertia in",
        "deflection at 0.5 c_min", ("docs/results/moving-load/check.txt",),
        check_txt("deflection at U = 0.50 c_min, less its shoulders' [m]", show=lambda a: f"{pct(a.rel)}",
                  target="within 5%")),
    Row("Moving load on floating ice, ice at h/8", _V + "water.md", "plate on water of finite depth, its inertia in",
        "deflection at 0.5 c_min; over rest; its motion (water at h/4)", ("docs/results/moving-load-fine/check.txt",),
        check_txt("deflection at U = 0.50 c_min, less its shoulders' [m]", "over the deflection at rest, same run [-]",
                  "deflection's motion over its window at speed [-]",
                  show=lambda a, b, c: f"{pct(a.rel)}; {b.measured:.3f} against {b.reference:.3f} ({pct(b.rel)}); "
                                       f"{100 * c.measured:.1f}%",
                  target="within 5% each; motion 3% or less")),
    Row("Mutation check", _V + "mutation-check.md", "-", "physics terms broken once each",
        ("docs/results/mutations.md",), mutations()),
    Row("Speed, CPU", "benchmarks/results/README.md", "PySPH 1.0b2, side by side", "plate: PySPH's time over icesph's",
        ("benchmarks/results/peers.md",),
        study(_peers, show=lambda v: f"{v:g} times", target="10 times or more", within=lambda v: v >= 10.0)),
    Row("Speed, CPU, water", "benchmarks/results/README.md", "PySPH 1.0b2, side by side",
        "dam break: PySPH's time over icesph's; fronts", ("benchmarks/results/dambreak.md",),
        study(_dambreak, show=lambda v: f"{v[0]:g} times; fronts {v[1]} (PySPH {v[2]})",
              target="10 times or more, front no worse", within=lambda v: v[0] >= 10.0)),
    Row("Speed, CPU, icebreaker in water", "benchmarks/results/README.md", "the same case on buoyancy alone",
        "reduced icebreakers, water 0.7 m deep: particles, step time and, with the ice sub-stepped, wall time "
        "per simulated second, over dry",
        ("benchmarks/results/icebreaker_water.md", "benchmarks/results/icebreaker_water.json"),
        study(_icebreaker_water, show=lambda v: f"particles x{v[0]:g} to {v[1]:g}, step x{v[2]:g} to {v[3]:g}; "
                                                f"sub-stepped x{v[4]:g} to {v[5]:g} per simulated second",
              target="a water particle no dearer than an ice one (time x particles or less, in each case)",
              within=lambda v: v[6])),
    Row("Memory", "benchmarks/results/README.md", "-", "3D ice, float32, bytes per particle",
        ("benchmarks/results/memory.md",),
        study(_memory, show=lambda v: f"{v[0]:g} B (cell walk); {v[1]:g} B (list)", target="300 B or less",
              within=lambda v: v[0] <= 300.0)),
]


# --- rendering -----------------------------------------------------------------------------------------------

def _link(text: str, path: str, here: str) -> str:
    return f"[{text}]({os.path.relpath(ROOT / path, (ROOT / here).parent).replace(os.sep, '/')})"


def _source_cell(sources: tuple[str, ...], here: str) -> str:
    if len(sources) <= 2:
        return "<br>".join(_link(s, s, here) for s in sources)
    # many runs of one sweep: the common part once, each run's own part a link, e.g. ..._{v0.115, v0.23}/check.md
    head = os.path.commonprefix(list(sources))
    head = head[:max(head.rfind(c) for c in "/_-") + 1]
    tail = os.path.commonprefix([s[::-1] for s in sources])[::-1]
    tail = tail[tail.find("/"):] if "/" in tail else ""
    parts = ", ".join(_link(s[len(head):len(s) - len(tail)], s, here) for s in sources)
    return f"{head}{{{parts}}}{tail}"


def read_row(row: Row, root: Path = ROOT) -> Figure:
    """The row's figure from its files under ``root``; a missing or unreadable file names itself."""
    texts = []
    for s in row.sources:
        p = root / s
        if not p.is_file():
            raise ResultFileError(f"{row.case}: result file {s} is missing")
        texts.append(p.read_text())
    try:
        fig = row.read(texts)
    except (ResultFileError, KeyError, ValueError, IndexError) as e:
        raise ResultFileError(f"{row.case} ({row.what}): {', '.join(row.sources)}: {e}") from e
    if fig.verdict not in VERDICTS:
        raise ResultFileError(f"{row.case}: verdict {fig.verdict!r} is none of {VERDICTS}")
    return fig


def render(here: str, rows: list[Row] = ROWS, root: Path = ROOT) -> str:
    """The table and its legend as the file ``here`` (from the repository root) holds them."""
    out = ["| case | reference | what is measured | measured | target | result | source |",
           "|---|---|---|---|---|---|---|"]
    for row in rows:
        f = read_row(row, root)
        verdict = f"**{f.verdict}**" if f.verdict == "short" else f.verdict
        out.append(f"| {_link(row.case, row.page, here)} | {row.reference} | {row.what} | {f.measured} | "
                   f"{f.target} | {verdict} | {_source_cell(row.sources, here)} |")
    legend = ("*pass*: the case's check printed PASS for every figure of the row, as its result file records. "
              "*short*: it printed FAIL, or the figure misses the target. *met*: the file records the figure "
              "without a verdict of its own (a study, a benchmark), and the figure is inside the target. "
              "Written by `python docs/results_table.py` from the files in the last column; "
              "`tests/test_results_table.py` fails when this table differs from what they give.")
    out += ["", *textwrap.wrap(legend, 110, break_on_hyphens=False)]
    return "\n".join(out)


def splice(text: str, table: str) -> str:
    """``text`` with the part between the markers replaced by ``table``."""
    if text.count(BEGIN) != 1 or text.count(END) != 1 or text.index(BEGIN) > text.index(END):
        raise ValueError(f"expected one {BEGIN} followed by one {END}")
    head, rest = text.split(BEGIN)
    _, tail = rest.split(END)
    return f"{head}{BEGIN}\n{table}\n{END}{tail}"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    g = p.add_mutually_exclusive_group()
    g.add_argument("--check", action="store_true", help="only compare; exit 1 if a file's table is stale")
    g.add_argument("--print", action="store_true", help="print the table as README.md holds it")
    args = p.parse_args(argv)
    if args.print:
        print(render("README.md"))
        return 0
    stale = []
    for here in TARGETS:
        path = ROOT / here
        text = path.read_text()
        new = splice(text, render(here))
        if new != text:
            stale.append(here)
            if not args.check:
                path.write_text(new)
    if args.check and stale:
        print(f"stale results table in {', '.join(stale)}: run python docs/results_table.py", file=sys.stderr)
        return 1
    print(("rewrote " + ", ".join(stale)) if stale else "tables up to date")
    return 0


if __name__ == "__main__":
    sys.exit(main())
