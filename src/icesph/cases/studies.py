"""What the validation studies beside each case share: reuse a completed run, and write a result table with
the command that produced it."""

from __future__ import annotations

import json
import sys
from pathlib import Path

__all__ = ["RESULTS", "completed_run", "write_table"]

#: where the studies write their tables (docs/results of the source tree)
RESULTS = Path(__file__).resolve().parents[3] / "docs" / "results"


def completed_run(cfg, out: Path) -> dict:
    """The time series of the run of ``cfg`` in ``out``: the one there when it completed with this very
    case file, else a new run (which overwrites whatever was there)."""
    from ..config import load_case
    from ..io.timeseries import read_timeseries
    from ..run import run_case

    out = Path(out)
    if (out / "summary.json").is_file() and (out / "case.toml").is_file():
        if json.loads((out / "summary.json").read_text()).get("status") == "completed" and \
                load_case(out / "case.toml") == cfg:
            return read_timeseries(out / "timeseries.csv")
    return run_case(cfg, out, overwrite=True, progress=False).series


def write_table(path: Path, module: str, note: str, header: list[str], rows: list[list], tail: list[str] = ()) -> Path:
    """``path`` (markdown): the command (``python -m MODULE`` and this process's arguments), ``note``, the
    table, then ``tail`` lines."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = [f"Produced by `python -m {module} {' '.join(sys.argv[1:])}`.".replace(" `.", "`."), "", note, "",
             "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(v) for v in r) + " |" for r in rows]
    lines += ["", *tail] if tail else []
    path.write_text("\n".join(lines) + "\n")
    return path
