"""Where the shipped cases are found. A case is a sub-package of :mod:`icesph.cases` with

* ``case.toml``: the shipped case file (full resolution);
* ``Setup``: the pydantic model of its ``[setup]`` table, with a ``kind`` literal equal to the case name;
* ``build(config, builder) -> CaseBuild``: lays out particles, bodies, loads and probes;
* ``QUICK``: ``--set`` style overrides for the quick variant that runs in the test suite;
* ``check(run_dir, series, config) -> list[CheckResult]``: the physical metrics against their references;
* optionally ``postprocess(run_dir, series, config) -> list[Path]``: the case's own plots.
"""

from __future__ import annotations

import importlib
from pathlib import Path

__all__ = ["CASES", "case_module", "case_names", "case_path", "setup_models"]

#: case name -> sub-package name
CASES = {
    "oscillating-plate": "oscillating_plate",
    "cantilever": "cantilever",
    "three-point-bending": "three_point_bending",
    "floating-beam": "floating_beam",
}


def case_names() -> list[str]:
    return list(CASES)


def case_module(name: str):
    return importlib.import_module(f"icesph.cases.{CASES[name]}")


def case_path(name: str) -> Path:
    return Path(__file__).parent / CASES[name] / "case.toml"


def setup_models() -> list:
    return [case_module(name).Setup for name in CASES]
