"""What a case's build returns, and the result of a check."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Probe", "CaseBuild", "CheckResult", "format_checks"]


@dataclass(frozen=True)
class Probe:
    """A material-point probe: the displacement component ``component`` (0, 1, 2 for x, y, z) [m] of the
    material point that starts at ``point`` [m], interpolated from the solid particles around it."""

    name: str
    point: tuple[float, float, float]
    component: int


@dataclass
class CaseBuild:
    """probes: recorded in timeseries.csv; reference: t [s] -> {probe name: reference values} for plots."""

    probes: list[Probe] = field(default_factory=list)
    reference: Callable[[np.ndarray], dict[str, np.ndarray]] | None = None
    reference_label: str = "reference"


@dataclass(frozen=True)
class CheckResult:
    name: str
    measured: float
    reference: float
    tolerance: str
    passed: bool
    unit: str = ""


def format_checks(results: list[CheckResult]) -> str:
    lines = [f"{'metric':<36} {'measured':>14} {'reference':>14}  {'tolerance':<22} result"]
    for r in results:
        lines.append(
            f"{r.name:<36} {r.measured:>14.6g} {r.reference:>14.6g}  {r.tolerance:<22} "
            f"{'PASS' if r.passed else 'FAIL'}"
        )
    return "\n".join(lines)
