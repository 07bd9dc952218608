"""The kernel specialisations of the shipped cases, for the ahead-of-time CUDA build
(:mod:`icesph.integration.cuda_build`) and the benchmarks: each case file, with the options its solver would
run with, in 2D and 3D and in both precisions, plus the settings that the shipped cases expose but leave off
by default (:data:`VARIANTS`: Coulomb friction on the sloping structure, the paper's artificial stress, the
neighbour search that walks the cells, the renormalised density diffusion). The 3D variants matter: the rates, constitutive, dummy and neighbour
kernels specialise on the dimension."""

from __future__ import annotations

from dataclasses import replace

from ..integration.cuda_build import Specialisation
from ..types import scalar_type
from .registry import case_names, quick_overrides

__all__ = ["VARIANTS", "case_specialisations"]

#: settings the shipped cases expose but leave off by default: case name -> --set overrides
VARIANTS = {
    "sloping-structure": [["setup.friction_coefficient=0.2"]],
    "three-point-bending": [["numerics.artificial_stress_epsilon=0.3"],
                            ["numerics.artificial_stress_epsilon=0.3", "numerics.neighbor_search=cells"]],
    # the cell walk instead of the stored list (icesph.neighbors.access), with water, friction and a hull
    "icebreaker": [["numerics.neighbor_search=cells"]],
    # Antuono's renormalised density diffusion, one more pass over the water
    "flexural-wave": [['water.diffusion_form="renormalised"']],
}


def case_specialisations(dims=(2, 3), precisions=("float32", "float64")) -> list[Specialisation]:
    """The specialisations of the shipped cases (their quick variants' models: the same kernels as the
    full ones) and of :data:`VARIANTS`, in each of ``dims`` and ``precisions``."""
    from ..config import load_case
    from ..integration.solver import run_features
    from ..run import Simulation

    specs = []
    for name in case_names():
        for extra in [[]] + VARIANTS.get(name, []):
            cfg = load_case(name, quick_overrides(name) + extra)
            model, options = Simulation.model_of(cfg)
            features = run_features(model, options)
            label = name + "".join(f" {e}" for e in extra)
            for dim in dims:
                for precision in precisions:
                    f = replace(features, dim=dim, F=scalar_type(precision))
                    specs.append(Specialisation(f"{label} ({dim}D, {precision})", f, options, model.material,
                                                cfg.numerics.h_over_dx))
    return specs
