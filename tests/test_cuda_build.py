"""Every kernel the shipped cases launch builds for CUDA (sm_80 and sm_90, float32 and float64, 2D and 3D),
on a machine without a GPU: Warp's ahead-of-time build (NVRTC and ptxas, as a GPU run would).

The built modules are kept in a folder of the temp directory named by the Warp version (or
ICESPH_CUDA_BUILD_DIR), whose files are named by each module's hash: a cold build (CI) takes about 1.5
minutes on a 2-core machine, a rerun with nothing changed a tenth of a second.
"""

import os
import platform
import sys
import tempfile
from pathlib import Path

import pytest
import warp as wp

from icesph.cases.specialisations import case_specialisations
from icesph.integration.cuda_build import build_cuda, run_kernels
from icesph.materials.kernels import constitutive_kernel
from icesph.sph.params import Features, sph_params_type
from icesph.sph.work import work_struct
from icesph.types import DeviceFunctions, mat_type
from icesph.views import fields_struct

ARCHS = (80, 90)

pytestmark = pytest.mark.skipif(not hasattr(wp, "compile_aot_module") or sys.platform == "darwin",
                                reason="a Warp without ahead-of-time builds, or without CUDA (macOS)")


def _build_dir() -> Path:
    d = os.environ.get("ICESPH_CUDA_BUILD_DIR") or Path(tempfile.gettempdir()) / f"icesph-cuda-build-{wp.config.version}"
    Path(d).mkdir(parents=True, exist_ok=True)
    return Path(d)


def test_the_enumeration_covers_every_feature_in_both_dimensions_and_precisions():
    specs = case_specialisations()
    for dim in (2, 3):
        for precision in ("float32", "float64"):
            mine = [s for s in specs if s.dim == dim and s.precision == precision]
            assert any(s.friction_on for s in mine), "Coulomb friction"
            assert any(s.options.artificial_stress_epsilon > 0 for s in mine), "artificial stress"
            assert any(s.options.hourglass > 0 for s in mine), "hourglass control"
            assert any(s.options.water is not None for s in mine), "water"
            assert any(s.features.water_diffusion == "renormalised" for s in mine), "renormalised diffusion"
            assert any(s.options.kernel_correction for s in mine), "kernel correction"
            assert any(hasattr(s.material, "cohesion") for s in mine), "Drucker-Prager"
            assert any(not hasattr(s.material, "cohesion") for s in mine), "linear elastic"
            assert any(s.options.neighbor_search == "cells" and s.friction_on for s in mine), "cell walk"
            assert any(s.options.neighbor_search == "cells" and s.options.artificial_stress_epsilon > 0 for s in mine), "cell walk"


@pytest.mark.slow
def test_every_kernel_of_the_shipped_cases_builds_for_cuda():
    kernels = {}
    for spec in case_specialisations():
        for name, k in run_kernels(spec).items():
            kernels.setdefault(k.module.name, k)
    # no adjoints: nothing differentiates through a step, and they would double the build
    assert [m for m, k in kernels.items() if k.options.get("enable_backward", True)] == []
    built = build_cuda(kernels.values(), archs=ARCHS, module_dir=_build_dir())
    for name in kernels:
        for arch in ARCHS:
            path = Path(built[name][arch])
            assert path.suffix == ".cubin" and path.stat().st_size > 0, (name, arch)


@wp.func_native("""
    __builtin_ia32_pause();
    return dt;
""")
def host_only(dt: wp.float32) -> wp.float32: ...


def _material_with_a_host_only_call(F):
    """A material law whose update calls an x86 builtin: fine on the CPU, undefined under NVRTC."""
    M = mat_type(F)

    @wp.struct
    class Params:
        shear_modulus: F

    @wp.func
    def update(sigma: M, eps_p: F, grad_v: M, dt: F, p: Params):
        return sigma + (host_only(dt) * p.shear_modulus) * grad_v, eps_p

    @wp.func
    def shear_stiffness(eps_p: F, p: Params) -> F:
        return p.shear_modulus

    return DeviceFunctions(Params=Params, update=update, shear_stiffness=shear_stiffness)


def test_a_specialisation_that_cannot_build_for_cuda_fails_the_build(tmp_path):
    F = wp.float32
    M = mat_type(F)
    material = _material_with_a_host_only_call(F)
    broken = constitutive_kernel(Features(dim=3, F=F), material)
    with pytest.raises(Exception, match="CUDA kernel build failed"):
        build_cuda([broken], archs=(90,), module_dir=tmp_path)
    # the same specialisation builds and runs on the CPU: only the CUDA build tells
    if platform.machine() not in ("x86_64", "AMD64"):
        return  # the builtin is x86's
    mp = material.Params()
    mp.shear_modulus = F(2.0)
    p = sph_params_type(F)()
    p.dt = F(0.5)
    grad = wp.array([[[1.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]], dtype=M, device="cpu")
    eye = wp.array([[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]], dtype=M, device="cpu")
    fin, fout, work = fields_struct(F)(), fields_struct(F)(), work_struct(F)()
    fin.stress, fin.eps_p = wp.zeros(1, dtype=M, device="cpu"), wp.zeros(1, dtype=F, device="cpu")
    fout.stress, fout.eps_p = wp.zeros(1, dtype=M, device="cpu"), wp.zeros(1, dtype=F, device="cpu")
    fout.rho = wp.ones(1, dtype=F, device="cpu")
    work.grad_v, work.stress_term = grad, eye
    wp.launch(broken, 1, inputs=[0, fin, p, mp], outputs=[fout, work], device="cpu")
    assert fout.stress.numpy()[0, 0, 0] == pytest.approx(1.0)  # sigma + dt G L = 0.5 * 2 * 1
