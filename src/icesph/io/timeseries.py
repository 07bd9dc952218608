"""``timeseries.csv``: a header row, then one row per output step, each written whole and flushed.

A row is one ``write`` of a complete line, so a crash can at worst lose the last row; it never leaves a
partial row that parses as a number.
"""

from __future__ import annotations

import csv
import os
from pathlib import Path

import numpy as np

__all__ = ["TimeSeriesWriter", "read_timeseries"]


class TimeSeriesWriter:
    def __init__(self, path: str | Path, columns: list[str], append: bool = False):
        self.path = Path(path)
        self.columns = columns
        if append:
            with open(self.path) as f:
                header = f.readline().rstrip("\n").split(",")
            if header != columns:
                raise ValueError(f"{self.path}: its columns {header} are not this run's {columns}")
            self._file = open(self.path, "a", buffering=1)
        else:
            self._file = open(self.path, "w", buffering=1)
            self._file.write(",".join(columns) + "\n")
            self._file.flush()

    def write(self, row: dict) -> None:
        line = ",".join(repr(float(row[c])) if c not in ("step",) else str(int(row[c])) for c in self.columns)
        self._file.write(line + "\n")
        self._file.flush()

    def close(self) -> None:
        if not self._file.closed:
            self._file.flush()
            os.fsync(self._file.fileno())
            self._file.close()


def read_timeseries(path: str | Path) -> dict[str, np.ndarray]:
    """Columns of a ``timeseries.csv`` as float arrays (an incomplete last line is dropped)."""
    with open(path, newline="") as f:
        text = f.read()
    lines = text.split("\n")
    complete = lines[:-1] if not text.endswith("\n") else lines
    rows = list(csv.reader([line for line in complete if line]))
    header, body = rows[0], rows[1:]
    data = np.array(body, dtype=float).reshape(len(body), len(header))
    return {name: data[:, k] for k, name in enumerate(header)}
