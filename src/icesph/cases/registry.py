"""Where the shipped cases are found. A case is a sub-package of :mod:`icesph.cases` with

* ``case.toml``: the shipped case file (full resolution); a case may ship further parameter sets as other
  TOML files of its folder, registered as ``"name": "package/file.toml"``;
* ``__init__.py``: what the case is (its docstring) and ``Setup``, the pydantic model of its ``[setup]``
  table, with a ``kind`` literal equal to the case name. It imports pydantic and the host-only models it
  needs, never the solver: validating a case file (:mod:`icesph.config`) imports this and nothing of Warp;
* ``case.py`` (:func:`case_module`): ``build(config, builder) -> CaseBuild``, which lays out particles,
  bodies, loads and probes; ``QUICK``, ``--set`` style overrides for the quick variant that runs in the test
  suite (``QUICKS``, case name -> overrides, for a further case file whose quick variant differs); ``check(run_dir, series, config) -> list[CheckResult]``, the physical metrics against their
  references; optionally ``details(run_dir, series, config)`` (figures beside the check) and
  ``postprocess(run_dir, series, config) -> list[Path]`` (the case's own plots);
* optionally ``study.py`` (:func:`study_module`): the studies that reproduce the case's result tables,
  ``main(argv)`` behind ``icesph study CASE NAME`` (:mod:`icesph.cases.studies`).
"""

from __future__ import annotations

import importlib
from pathlib import Path

__all__ = ["CASES", "case_module", "case_names", "case_path", "quick_overrides", "setup_kinds", "setup_model",
           "study_module"]

#: case name -> sub-package name
CASES = {
    "oscillating-plate": "oscillating_plate",
    "cantilever": "cantilever",
    "three-point-bending": "three_point_bending",
    "floating-beam": "floating_beam",
    "floating-beam-water": "floating_beam/case_water.toml",
    "floating-plate": "floating_plate",
    "icebreaker": "icebreaker",
    "icebreaker-60mm": "icebreaker/case_60mm.toml",
    "icebreaker-reduced": "icebreaker/case_reduced.toml",
    "icebreaker-reduced-60mm": "icebreaker/case_reduced_60mm.toml",
    "sloping-structure": "sloping_structure",
    "hydrostatic-tank": "hydrostatic_tank",
    "hydrostatic-tank-3d": "hydrostatic_tank/case_3d.toml",
    "dam-break": "dam_break",
    "added-mass": "added_mass",
    "added-mass-plate": "added_mass/case_plate.toml",
    "flexural-wave": "flexural_wave",
    "moving-load": "moving_load",
    "moving-load-buoyancy": "moving_load/case_buoyancy.toml",
    "moving-load-fine": "moving_load/case_fine.toml",
    "sloping-structure-31mpa": "sloping_structure/case_31mpa.toml",
    "sloping-structure-water": "sloping_structure/case_water.toml",
}


def case_names() -> list[str]:
    return list(CASES)


def _split(name: str) -> tuple[str, str]:
    package, _, file = CASES[name].partition("/")
    return package, file or "case.toml"


def setup_kinds() -> list[str]:
    """The values of ``[setup] kind``: one per case package, the name of its ``case.toml``."""
    return [name for name, where in CASES.items() if "/" not in where]


def setup_model(kind: str):
    """The ``Setup`` model of the case package of ``kind`` (light: no solver, no Warp)."""
    return importlib.import_module(f"icesph.cases.{_split(kind)[0]}").Setup


def case_module(name: str):
    """The build and check of a shipped case, or of the case whose ``[setup] kind`` is ``name``: its
    package's ``case`` module."""
    return importlib.import_module(f"icesph.cases.{_split(name)[0]}.case")


def quick_overrides(name: str) -> list[str]:
    """The ``--set`` overrides of a shipped case's quick variant: ``QUICKS[name]`` of its package's case module
    where a further case file of the package has a quick variant of its own, else the package's ``QUICK``."""
    module = case_module(name)
    return list(getattr(module, "QUICKS", {}).get(name, module.QUICK))


def study_module(name: str):
    """The studies of a shipped case (or kind): its package's ``study`` module, None when it has none."""
    package = _split(name)[0]
    if not (Path(__file__).parent / package / "study.py").is_file():
        return None
    return importlib.import_module(f"icesph.cases.{package}.study")


def case_path(name: str) -> Path:
    package, file = _split(name)
    return Path(__file__).parent / package / file
