"""Mutation check: does a plainly wrong physics term make at least one test fail? (Not part of the suite.)

Each physics term of the step (and of the resistance estimates, the resistance window's error and
the breaking pattern's measures) is mutated
once or twice by hand (a sign flip, a factor of two or a wrong power) in a copy of
``src/`` and ``tests/`` under a scratch folder, the test files that should notice are run there (stopping at
the first failure), and the copy is restored. The table goes to ``docs/results/mutations.md``.

    ICESPH_THREADS=1 .venv/bin/python tests/mutation_check.py [--only NAME ...] [--scratch DIR]

A mutation "survives" when every listed test passes with it in place; the table says which test caught the
others. Runtime: 2 to 25 s per mutation on one core (the kernels recompile).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

PAIRS = "tests/test_pair_terms.py"
HOURGLASS = "tests/test_hourglass.py"
DRY = "tests/test_dry_top.py"
WATER = "tests/test_water.py"
FRICTION = "tests/test_friction.py"
DP = "tests/test_drucker_prager.py"
ELASTIC = "tests/test_elastic_dynamics.py"
OBJECTIVE = "tests/test_material_objectivity.py"
OPERATORS = "tests/test_operators.py"
BODIES = "tests/test_bodies.py"
LOADS = "tests/test_body_loads.py"
KERNEL = "tests/test_kernel_function.py"
ESTIMATES = "tests/test_resistance_estimates.py"
HULL = "tests/test_hull.py"
BREAKING = "tests/test_icebreaker.py::test_breaking_measures_a_made_up_channel_and_pieces_exactly"
WINDOW = "tests/test_icebreaker.py::test_window_starts_when_the_bow_is_in_and_block_errors_shrink_with_noise"
WATER_PAIRS = "tests/test_water_pairs.py"
WATER_PHASE = "tests/test_water_phase.py"
MULTIRATE = "tests/test_multirate.py"
SEARCH = "tests/test_neighbor_search.py"

#: (name, term, what, file, old, new, test files in the order they are run)
MUTATIONS = [
    ("continuity-sign", "continuity (Eq. 5)", "drho sums (v_j - v_i).grad W instead of (v_i - v_j).grad W",
     "src/icesph/sph/rates.py", "drho += vol * wp.dot(-vji, gradw)", "drho += vol * wp.dot(vji, gradw)",
     [PAIRS]),
    ("continuity-x2", "continuity (Eq. 5)", "rho^{n+1} = rho + 2 dt rho drho",
     "src/icesph/sph/rates.py", "out.rho[i] = rhoi + p.dt * rhoi * drho", "out.rho[i] = rhoi + F(2.0) * p.dt * rhoi * drho",
     [PAIRS]),
    ("xsph-sign", "XSPH (Eq. 7)", "x moves with v - eps sum V W (v_j - v_i)",
     "src/icesph/sph/rates.py", "out.x[i] = xi + p.dt * (vi + p.xsph_eps * xsph)",
     "out.x[i] = xi + p.dt * (vi - p.xsph_eps * xsph)", [PAIRS]),
    ("xsph-x2", "XSPH (Eq. 7)", "the XSPH sum doubled",
     "src/icesph/sph/rates.py", "xsph += vol * wk * vji", "xsph += F(2.0) * vol * wk * vji", [PAIRS]),
    ("viscosity-sign", "artificial viscosity", "a += m_j Pi_ij grad W (pulls an approaching pair together)",
     "src/icesph/sph/momentum.py", "acc -= (pr.mass[j] * pi_ij) * gradw", "acc += (pr.mass[j] * pi_ij) * gradw", [PAIRS]),
    ("viscosity-x2", "artificial viscosity", "Pi_ij over (rho_i + rho_j) instead of their mean (a factor 1/2)",
     "src/icesph/sph/momentum.py", "/ (F(0.5) * (rhoi + rhoj))", "/ (rhoi + rhoj)", [PAIRS]),
    ("stress-sign", "stress divergence (Eq. 6)", "the pair force m_j T_ij grad W with its sign flipped",
     "src/icesph/sph/momentum.py", "                fij = pr.mass[j] * (t * gradw)\n",
     "                fij = -pr.mass[j] * (t * gradw)\n", [PAIRS]),
    ("stress-x2", "stress divergence (Eq. 6)", "the pair force doubled",
     "src/icesph/sph/momentum.py", "                fij = pr.mass[j] * (t * gradw)\n",
     "                fij = F(2.0) * pr.mass[j] * (t * gradw)\n", [PAIRS]),
    ("stress-neighbour-x2", "stress divergence (Eq. 6)", "T_ij = S_i + 2 S_j (the neighbour's term doubled)",
     "src/icesph/sph/pair.py", "t = s_i + s[j]", "t = s_i + F(2.0) * s[j]", [PAIRS]),
    ("hooke-x2", "stress rate (Hooke)", "2G doubled in the elastic stress rate",
     "src/icesph/materials/objective.py", "rate = F(2.0) * shear_modulus", "rate = F(4.0) * shear_modulus",
     [ELASTIC]),
    ("hourglass-sign", "hourglass control", "a -= 2 zeta G Lambda / rho (an anti-spring)",
     "src/icesph/sph/momentum.py", "acc += (F(2.0) * p.hourglass * gi / rhoi) * h_new",
     "acc -= (F(2.0) * p.hourglass * gi / rhoi) * h_new", [HOURGLASS]),
    ("hourglass-x2", "hourglass control", "4 zeta G Lambda / rho",
     "src/icesph/sph/momentum.py", "acc += (F(2.0) * p.hourglass * gi / rhoi) * h_new",
     "acc += (F(4.0) * p.hourglass * gi / rhoi) * h_new", [HOURGLASS]),
    ("hourglass-rate-x2", "hourglass control", "the accumulated Lambda grows twice as fast",
     "src/icesph/sph/momentum.py", "hg_rate += (share * pr.mass[j] / rhoj * dwdr_r) * e",
     "hg_rate += (F(2.0) * share * pr.mass[j] / rhoj * dwdr_r) * e", [HOURGLASS]),
    ("buoyancy-sign", "buoyancy (Eq. 11)", "buoyancy along -up",
     "src/icesph/water/buoyancy.py", "return ratio * (g_mag * up - drag)", "return ratio * (-g_mag * up - drag)",
     [DRY, WATER]),
    ("buoyancy-x2", "buoyancy (Eq. 11)", "twice the submerged volume's buoyancy (and drag)",
     "src/icesph/water/buoyancy.py", "ratio = s * rho_w / rho", "ratio = F(2.0) * s * rho_w / rho", [DRY, WATER]),
    ("buoyancy-level", "buoyancy (Eq. 11)", "submerged fraction centred a whole spacing off (+1 instead of +1/2)",
     "src/icesph/water/buoyancy.py", "/ cell + F(0.5), F(0.0), F(1.0))", "/ cell + F(1.0), F(0.0), F(1.0))",
     [DRY, WATER]),
    ("drytop-sign", "dry top", "the dry top's missing water column pushes down",
     "src/icesph/sph/momentum.py", "acc += (p.water_density * p.g_mag * sub * p.dry_area / mi) * p.up",
     "acc -= (p.water_density * p.g_mag * sub * p.dry_area / mi) * p.up", [DRY]),
    ("drytop-x2", "dry top", "the dry top's water column doubled",
     "src/icesph/sph/momentum.py", "sub * p.dry_area / mi", "F(2.0) * sub * p.dry_area / mi", [DRY]),
    ("drytop-covered", "dry top", "a particle counts as covered by an ice particle up to 2.5 spacings above",
     "src/icesph/sph/momentum.py", "dz < F(1.5) * p.cell", "dz < F(2.5) * p.cell", [DRY]),
    ("friction-sign", "Coulomb friction", "the friction pushes along the sliding",
     "src/icesph/sph/momentum.py", "acc += mu_push * fric", "acc -= mu_push * fric", [FRICTION]),
    ("friction-x2", "Coulomb friction", "twice mu f_n",
     "src/icesph/sph/momentum.py", "acc += mu_push * fric", "acc += F(2.0) * mu_push * fric", [FRICTION]),
    ("friction-reaction-sign", "Coulomb friction", "the body's reaction to the friction flipped",
     "src/icesph/bodies/forces.py", "fij = fij + (q * mu) * w.friction[j]", "fij = fij - (q * mu) * friction[j]",
     [FRICTION]),
    ("return-sign", "return map (Drucker-Prager)", "the mean stress moved the wrong way on the cone return",
     "src/icesph/materials/drucker_prager.py", "(p_tr - K * mp.eta_bar * dgamma) * eye",
     "(p_tr + K * mp.eta_bar * dgamma) * eye", [DP]),
    ("return-x2", "return map (Drucker-Prager)", "the consistency stiffness G + K eta eta_bar with 2G",
     "src/icesph/materials/drucker_prager.py", "G + K * mp.eta * mp.eta_bar", "F(2.0) * G + K * mp.eta * mp.eta_bar",
     [DP]),
    ("return-deviator-sign", "return map (Drucker-Prager)", "the deviator scaled by 1 + G dgamma / sqrt(J2)",
     "src/icesph/materials/drucker_prager.py", "scale = F(1.0) - G * dgamma / q_tr", "scale = F(1.0) + G * dgamma / q_tr",
     [DP]),
    ("softening-x2", "return map (Drucker-Prager)", "the cohesion softens twice as fast",
     "src/icesph/materials/drucker_prager.py", "return wp.max(mp.residual, mp.cohesion - mp.softening * eps_p)",
     "return wp.max(mp.residual, mp.cohesion - F(2.0) * mp.softening * eps_p)", [DP]),
    ("jaumann-sign", "Jaumann stress rate", "the spin term sigma Omega - Omega sigma (the stress turns against the body)",
     "src/icesph/materials/objective.py", "return omega * sigma - sigma * omega",
     "return sigma * omega - omega * sigma", [OBJECTIVE]),
    ("hooke-bulk-x2", "stress rate (Hooke)", "2K instead of K on the volumetric strain rate",
     "src/icesph/materials/objective.py", "+ bulk_modulus * tr * eye", "+ F(2.0) * bulk_modulus * tr * eye",
     [OBJECTIVE]),
    ("sfdi-x2", "SFDI (Eq. 8)", "N_i doubled (the gradient halved)",
     "src/icesph/sph/rates.py", "nmat += wp.outer(-xij, b)", "nmat += F(2.0) * wp.outer(-xij, b)", [OPERATORS]),
    ("sfdi-transpose", "SFDI (Eq. 8)", "A_i = sum x_ji (x) (v_j - v_i) W / r^2 (L transposed: the spin flipped)",
     "src/icesph/sph/rates.py", "lhs += wp.outer(vji, b)", "lhs += wp.outer(b, vji)", [OPERATORS]),
    ("correction-x2", "kernel-gradient correction", "the correction matrix B built from twice the sum",
     "src/icesph/sph/rates.py", "bmat += vol * wp.outer(-xij, gradw)", "bmat += F(2.0) * vol * wp.outer(-xij, gradw)",
     [OPERATORS, PAIRS]),
    ("artstress-sign", "artificial stress (Eq. 6)", "R = +eps sigma / rho^2 on the tensile principal stresses",
     "src/icesph/sph/artificial_stress.py", "scale = -eps / (rho * rho)", "scale = eps / (rho * rho)", [OPERATORS]),
    ("artstress-pair-sign", "artificial stress (Eq. 6)", "T_ij = S_i + S_j - f^n (R_i + R_j)",
     "src/icesph/sph/pair.py", "t = t + fn * (r_i + art_stress[j])", "t = t - fn * (r_i + art_stress[j])",
     [OPERATORS, PAIRS]),
    ("artstress-exponent", "artificial stress (Eq. 6)", "f_ij^(n+1) instead of f_ij^n",
     "src/icesph/sph/pair.py", "        fn = F(1.0)\n", "        fn = f\n", [OPERATORS, PAIRS]),
    ("dummy-x2", "dummy particles (Eq. 9)", "the dummy stress twice the Shepard mean of the ice's",
     "src/icesph/boundaries/dummy.py", "sig = acc / wsum", "sig = F(2.0) * acc / wsum", [OPERATORS, BODIES]),
    ("bodyforce-sign", "ice force on a body (Eq. 10)", "the pair forces summed with their sign flipped",
     "src/icesph/bodies/forces.py", "                acc += fij\n", "                acc -= fij\n", [BODIES, LOADS]),
    ("bodyforce-x2", "ice force on a body (Eq. 10)", "the impulse per step counted twice",
     "src/icesph/bodies/forces.py", "(p.dt * mi) * acc", "(F(2.0) * p.dt * mi) * acc", [BODIES, LOADS]),
    ("bodyforce-pull", "ice force on a body (Eq. 10)", "a frictionless body also pulled by the ice (max instead of min)",
     "src/icesph/bodies/forces.py", "q = wp.min(wp.dot(fij, nc), F(0.0))", "q = wp.max(wp.dot(fij, nc), F(0.0))",
     [BODIES, LOADS]),
    ("kernel3d-x2", "cubic B-spline kernel", "sigma_3 = 2 / (pi h^3)",
     "src/icesph/sph/kernel_function.py", "return 1.0 / (math.pi * h**3)", "return 2.0 / (math.pi * h**3)", [KERNEL]),
    ("lindqvist-bending-x2", "Lindqvist (1989)", "the bending term with 27/32 instead of 27/64",
     "src/icesph/resistance/estimates.py", "(27.0 / 64.0)", "(27.0 / 32.0)", [ESTIMATES]),
    ("lindqvist-speed-x2", "Lindqvist (1989)", "the crushing-and-bending speed factor 1 + 2.8 V / sqrt(g h)",
     "src/icesph/resistance/estimates.py", "1.4 * speed", "2.8 * speed", [ESTIMATES]),
    ("lindqvist-submersion-speed", "Lindqvist (1989)", "the submersion speed factor 1 + 4.7 V / sqrt(g L)",
     "src/icesph/resistance/estimates.py", "9.4 * speed", "4.7 * speed", [ESTIMATES]),
    ("riska-f1-x2", "Riska et al. (1997)", "f1 doubled (the parallel midbody's term)",
     "src/icesph/resistance/estimates.py", "(0.23, 4.58, 1.47, 0.29)", "(0.46, 4.58, 1.47, 0.29)", [ESTIMATES]),
    ("riska-stem-sign", "Riska et al. (1997)", "the stem-angle factor of C2 with its sign flipped",
     "src/icesph/resistance/estimates.py", "(1.0 + 0.063 * phi)", "(1.0 - 0.063 * phi)", [ESTIMATES]),
    ("apex-sign", "return map (Drucker-Prager)", "the apex return moves the mean stress the wrong way",
     "src/icesph/materials/drucker_prager.py", "return (p_tr - K * dev) * eye, eps",
     "return (p_tr + K * dev) * eye, eps", [DP]),
    ("kick-x2", "time integration", "the velocity kick over two steps' worth of acceleration",
     "src/icesph/sph/momentum.py", "vn = s.v[i] + kick * (s.a[i] + acc)", "vn = s.v[i] + F(2.0) * kick * (s.a[i] + acc)",
     [ELASTIC]),
    ("gravity-sign", "gravity", "gravity along +up",
     "src/icesph/sph/momentum.py", "acc += p.gravity", "acc -= p.gravity", [PAIRS]),
    ("block-average-error", "resistance window", "the block means' standard error over blocks, not sqrt(blocks)",
     "src/icesph/analysis.py", "/ np.sqrt(blocks)", "/ blocks", [WINDOW]),
    ("channel-half", "breaking pattern (check)", "the channel's width taken as its half width",
     "src/icesph/cases/icebreaker/case.py", 'out["channel_over_beam"] = 2.0 * half / s.ship.beam',
     'out["channel_over_beam"] = half / s.ship.beam', [BREAKING]),
    ("piece-size-layers", "breaking pattern (check)", "a piece's plan area counted over its layers too",
     "src/icesph/cases/icebreaker/case.py", "np.sqrt(sizes[ids - 1] / counts[-1])", "np.sqrt(sizes[ids - 1])",
     [BREAKING]),
    ("submerged-depth", "breaking pattern (check)", "submerged counted from the sheet's bottom, not H below it",
     "src/icesph/cases/icebreaker/case.py", "np.sum(z < bottom - s.thickness)", "np.sum(z < bottom)",
     [BREAKING]),
    ("drag-sign", "water drag", "the drag pushes along the velocity relative to the current",
     "src/icesph/water/buoyancy.py", "return ratio * (g_mag * up - drag)", "return ratio * (g_mag * up + drag)",
     [WATER]),
    ("drag-quadratic-x2", "water drag", "the quadratic drag doubled",
     "src/icesph/water/buoyancy.py", "drag_quadratic * wp.length(u)", "F(2.0) * drag_quadratic * wp.length(u)",
     [WATER]),
    ("hydrostatic-sign", "initial stress of a floating sheet", "the ice's weight above a particle pulls",
     "src/icesph/water/equilibrium.py", "s_vv = -ice_density * gravity * (top - z)",
     "s_vv = ice_density * gravity * (top - z)", [WATER, PAIRS]),
    ("hydrostatic-plane-strain", "initial stress of a floating sheet", "sigma_zz = 2 nu sigma_vv in plane strain",
     "src/icesph/water/equilibrium.py", "out[:, 2, 2] += poisson_ratio * s_vv",
     "out[:, 2, 2] += 2.0 * poisson_ratio * s_vv", [WATER, PAIRS]),
    ("lc-exponent", "characteristic length", "l_c = (D / (rho_w g))^(1/3)",
     "src/icesph/water/equilibrium.py", "return (rigidity / (water_density * gravity)) ** 0.25",
     "return (rigidity / (water_density * gravity)) ** (1.0 / 3.0)", [BREAKING]),
    ("cone-paper-x2", "Drucker-Prager cone", "the paper's eta with 3 sin(phi) instead of 6 sin(phi)",
     "src/icesph/materials/cone.py", "return 6.0 * math.sin(a) / d, 6.0 * math.cos(a) / d",
     "return 3.0 * math.sin(a) / d, 6.0 * math.cos(a) / d", [DP]),
    ("strength-to-cohesion", "Drucker-Prager cone", "the cohesion from the tensile strength without the eta p term",
     "src/icesph/materials/cone.py", "denom = math.sqrt(0.5 * float(np.sum(dev * dev))) + eta * p",
     "denom = math.sqrt(0.5 * float(np.sum(dev * dev)))", [DP, WATER]),
    ("contact-push-sign", "frictionless contact", "the ice slides along a body where the pair pulls, not pushes",
     "src/icesph/sph/rates.py", "push = wp.dot(t * gradw, nj) >= F(0.0)", "push = wp.dot(t * gradw, nj) <= F(0.0)",
     [BODIES]),
    ("hull-flare", "hull angles (measured)", "psi from the normal's x component instead of its z component",
     "src/icesph/bodies/hull.py", "math.acos(min(1.0, abs(n[2]) / np.linalg.norm(n)))",
     "math.acos(min(1.0, abs(n[0]) / np.linalg.norm(n)))", [HULL]),
    ("froude-force", "Froude scaling", "forces scaled by lambda^2",
     "src/icesph/resistance/estimates.py", '"force": 3.0', '"force": 2.0', [ESTIMATES]),
    # water as a phase
    ("interface-sign", "ice-water interface", "the water's pressure force on the ice with its sign flipped",
     "src/icesph/sph/momentum.py", "            acc += f_water / mi", "            acc -= f_water / mi",
     [WATER_PAIRS, WATER_PHASE]),
    ("interface-x2", "ice-water interface", "the water's pressure force on the ice doubled",
     "src/icesph/sph/momentum.py", "            acc += f_water / mi", "            acc += F(2.0) * f_water / mi",
     [WATER_PAIRS, WATER_PHASE]),
    ("diffusion-dropped", "density diffusion (delta-SPH)", "no density diffusion",
     "src/icesph/sph/fluid.py", "F(2.0) * p.w_delta * p.w_h * p.w_c0 * diffusion",
     "F(0.0) * p.w_delta * p.w_h * p.w_c0 * diffusion", [WATER_PAIRS]),
    ("diffusion-hydrostatic-sign", "density diffusion (delta-SPH)", "the hydrostatic part added, not taken out",
     "src/icesph/sph/fluid.py", "dynamic = (rhoj - rhoi) + p.w_rho0", "dynamic = (rhoj - rhoi) - p.w_rho0",
     [WATER_PAIRS]),
    ("diffusion-renormalised-sign", "density diffusion, renormalised (Antuono)", "the gradients' linear part added, not "
     "taken out", "src/icesph/sph/fluid.py", "dynamic = (rhoj - rhoi) + F(0.5) * wp.dot(",
     "dynamic = (rhoj - rhoi) - F(0.5) * wp.dot(", [WATER_PAIRS]),
    ("diffusion-renormalised-unrenormalised", "density diffusion, renormalised (Antuono)",
     "the gradient not renormalised (A taken as the identity)", "src/icesph/sph/fluid.py",
     "grad = wp.inverse(amat) * total", "grad = total", [WATER_PAIRS]),
    ("wall-pressure-x2", "wall pressure (Adami)", "a wall's pressure doubled in every pair",
     "src/icesph/boundaries/wall_pressure.py", "return p_f + rho_f * wp.dot(g_rel, x_wf)",
     "return F(2.0) * (p_f + rho_f * wp.dot(g_rel, x_wf))", [WATER_PAIRS, WATER_PHASE]),
    ("wall-pressure-hydrostatic-sign", "wall pressure (Adami)", "the hydrostatic part across the pair with its sign "
     "flipped", "src/icesph/boundaries/wall_pressure.py", "return p_f + rho_f * wp.dot(g_rel, x_wf)",
     "return p_f - rho_f * wp.dot(g_rel, x_wf)", [WATER_PAIRS, WATER_PHASE]),
    ("water-pressure-sign", "water momentum (WCSPH)", "the pressure pair force with its sign flipped",
     "src/icesph/sph/fluid.py", "return -(vol_i * vol_j * (p_i + p_j)) * gradw + f_visc",
     "return (vol_i * vol_j * (p_i + p_j)) * gradw + f_visc", [WATER_PAIRS, WATER_PHASE]),
    ("interface-core-sign", "interface core (coarse water on fine ice)", "the core pulls the water in, not out",
     "src/icesph/sph/fluid.py", "scale += p.w_core_force * q * q / r", "scale -= p.w_core_force * q * q / r",
     [WATER_PAIRS]),
    ("interface-core-linear", "interface core (coarse water on fine ice)", "the core's force falls as (1 - r/r0), "
     "not its square", "src/icesph/sph/fluid.py", "scale += p.w_core_force * q * q / r",
     "scale += p.w_core_force * q / r", [WATER_PAIRS]),
    ("ghost-sign", "the far face (water coarser than a thin floe)", "the columns pull the water towards the "
     "face", "src/icesph/sph/fluid.py", "return (-weight * vol_w * vol_k", "return (weight * vol_w * vol_k",
     [WATER_PAIRS]),
    ("ghost-reaction-off", "the far face (water coarser than a thin floe)", "the ice takes no reaction of the "
     "columns' push", "src/icesph/sph/momentum.py", "f_water -= ghost_force(", "f_water -= F(0.0) * ghost_force(",
     [WATER_PAIRS]),
    ("ghost-divergence-off", "the far face (water coarser than a thin floe)", "the columns left out of the "
     "water's density rate", "src/icesph/sph/fluid.py", "div += wp.dot(vi - vj, column.gradient(",
     "div += F(0.0) * wp.dot(vi - vj, column.gradient(", [WATER_PAIRS]),
    ("ghost-face-at-centre", "the far face (water coarser than a thin floe)", "the column starts at the top "
     "particle's centre, not at the face half a spacing above it", "src/icesph/sph/fluid.py",
     "d = x_w - (x_k + (F(0.5) * p.cell) * n_k)", "d = x_w - x_k", [WATER_PAIRS]),
    ("ghost-hydrostatic-sign", "the far face (water coarser than a thin floe)", "the pressure rises up the "
     "column", "src/icesph/sph/fluid.py", "* w0 + rho_w * wp.dot(g, n_k) * along", "* w0 - rho_w * wp.dot(g, n_k) * along",
     [WATER_PAIRS]),
    ("ghost-cover-off", "the far face (water coarser than a thin floe)", "the water beside a floe takes its columns' "
     "push too", "src/icesph/sph/fluid.py", "return wp.clamp(F(1.5) - lateral_min / p.cell, F(0.0), F(1.0))",
     "return F(1.0)",
     [WATER_PAIRS]),
    ("interface-core-equal-off", "interface core (water on ice, equal spacings)", "no core between the water and "
     "the ice at equal spacings", "src/icesph/sph/fluid.py", "return radius, (radius if coarse else 0.0), force",
     "return (radius if coarse else 0.0), (radius if coarse else 0.0), force", [WATER_PAIRS]),
    ("interface-core-walls", "interface core (water on ice, equal spacings)", "the core between the water and the "
     "walls at equal spacings too", "src/icesph/sph/fluid.py", "return radius, (radius if coarse else 0.0), force",
     "return radius, radius, force", [WATER_PAIRS]),
    ("water-continuity-sign", "water continuity", "the velocity divergence with its sign flipped",
     "src/icesph/sph/fluid.py", "div += volj * wp.dot(vi - vj, gradw)", "div -= volj * wp.dot(vi - vj, gradw)",
     [WATER_PAIRS, WATER_PHASE]),
    ("eos-x2", "equation of state", "p = 2 c0^2 (rho - rho0)",
     "src/icesph/sph/fluid.py", "w.pressure[i - pr.body_end] = p.w_c0_sq * (rho_new - p.w_rho0)",
     "w.pressure[i - pr.body_end] = F(2.0) * p.w_c0_sq * (rho_new - p.w_rho0)", [WATER_PAIRS, WATER_PHASE]),
    ("substep-held-force-dropped", "ice steps inside the water's", "the ice's steps between the water's take no water "
     "force (none held)", "src/icesph/sph/momentum.py", "f_water = w.water_force[i]", "f_water = V()", [MULTIRATE]),
    ("substep-mean-velocity-x2", "ice steps inside the water's", "the water sees the ice move at twice its mean velocity",
     "src/icesph/sph/fluid.py", "vj = (out.x[j] - w.x_macro[j]) * p.w_inv_dt",
     "vj = F(2.0) * (out.x[j] - w.x_macro[j]) * p.w_inv_dt", [MULTIRATE]),
    ("solid-rows-unmarked", "rows that meet the ice", "the list's build marks no row as meeting the ice",
     "src/icesph/neighbors/cell_list.py", "if j < nb.solid_end:", "if j < 0:", [SEARCH]),
    ("solid-rows-cells-unmarked", "rows that meet the ice", "the cell walk marks no row as meeting the ice",
     "src/icesph/neighbors/cell_list.py", "if j >= 0 and j < nb.solid_end:", "if j >= 0 and j < 0:", [SEARCH]),
    ("solid-rows-inverted", "rows that meet the ice", "the dummies walk the rows that meet no ice, and skip the others",
     "src/icesph/boundaries/dummy.py", "if not nb_meets_solid(nbr, i):", "if nb_meets_solid(nbr, i):", [OPERATORS, SEARCH]),
    ("solid-rows-water-skipped", "rows that meet the ice", "a body particle away from the ice skips the water's pairs too",
     "src/icesph/bodies/forces.py", "if p.water_pairs != 0:\n                walk = True",
     "if p.water_pairs != 0:\n                walk = walk", [SEARCH]),
    ("leak-behind-sign", "leak count", "a water particle in front of the ice's surface counted as inside",
     "src/icesph/diagnostics.py", "behind = np.einsum(\"ij,ij->i\", xw - ice[k], n) < 0.0",
     "behind = np.einsum(\"ij,ij->i\", xw - ice[k], n) > 0.0", [WATER_PHASE]),
    ("flexural-added-mass", "flexural-gravity waves", "the water's added mass left out of the plate on water",
     "src/icesph/cases/flexural_wave/theory.py", "/ (water_density + ice_density * thickness * k * t))",
     "/ (ice_density * thickness * k * t))", [WATER_PHASE]),
    ("flexural-bending-power", "flexural-gravity waves", "D k^4 for D k^5 in the plate on water",
     "src/icesph/cases/flexural_wave/theory.py", "(rigidity * k**5 + water_density * gravity * k)",
     "(rigidity * k**4 + water_density * gravity * k)", [WATER_PHASE]),
    ("floating-draft-5pc", "floating draft", "every floating sheet laid 5% deeper than rho_i h / rho_w",
     "src/icesph/water/equilibrium.py", "    return thickness * ice_density / water_density",
     "    return 1.05 * thickness * ice_density / water_density", [WATER_PHASE]),
    ("hydrostatic-density-sign", "the water's start", "the hydrostatic density falls with depth",
     "src/icesph/water/tank.py", "return density * (1.0 + gravity * depth / sound_speed ** 2)",
     "return density * (1.0 - gravity * depth / sound_speed ** 2)", [WATER_PHASE]),
    ("moving-load-cover", "moving load", "a cell the strip's edge cuts carries a whole cell's share",
     "src/icesph/sph/momentum.py", "scale = scale * wp.max(cover, F(0.0)) / p.cell",
     "scale = scale * wp.where(cover > F(0.0), F(1.0), F(0.0))", [OPERATORS]),
    ("moving-load-travel-x2", "moving load", "the accelerating strip travels U tau^2 / T_a, twice as far",
     "src/icesph/sph/loads.py", "return F(0.5) * tau * tau / accel_time", "return tau * tau / accel_time",
     [OPERATORS]),
]


def _copy(scratch: Path) -> None:
    if scratch.exists():
        shutil.rmtree(scratch)
    scratch.mkdir(parents=True)
    for name in ("src", "tests"):
        shutil.copytree(ROOT / name, scratch / name, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
    shutil.copy(ROOT / "pyproject.toml", scratch / "pyproject.toml")


def _run(scratch: Path, tests: list[str], timeout: float) -> tuple[str, str]:
    env = dict(os.environ, ICESPH_THREADS="1", PYTHONPATH=str(scratch / "src"))
    cmd = [sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", *tests]
    try:
        out = subprocess.run(cmd, cwd=scratch, env=env, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return "timeout", ""
    text = out.stdout + out.stderr
    failed = re.findall(r"^FAILED (\S+)", text, flags=re.M)
    if out.returncode == 0:
        return "survived", ""
    if failed:
        return "caught", failed[0].split(" - ")[0]
    return f"error (rc {out.returncode})", text.strip().splitlines()[-1] if text.strip() else ""


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="*", help="names of the mutations to run (default: all)")
    ap.add_argument("--scratch", type=Path, default=Path(os.environ.get("TMPDIR", "/tmp")) / "icesph-mutations")
    ap.add_argument("--timeout", type=float, default=900.0)
    args = ap.parse_args(argv)
    todo = [m for m in MUTATIONS if not args.only or m[0] in args.only]
    _copy(args.scratch)
    probe = subprocess.run([sys.executable, "-c", "import icesph; print(icesph.__file__)"], cwd=args.scratch,
                           env=dict(os.environ, PYTHONPATH=str(args.scratch / "src")), capture_output=True, text=True)
    assert str(args.scratch) in probe.stdout, f"the copy is not the one imported: {probe.stdout} {probe.stderr}"
    rows = []
    for name, term, what, rel, old, new, tests in todo:
        path = args.scratch / rel
        clean = path.read_text()
        assert clean.count(old) == 1, f"{name}: {old!r} occurs {clean.count(old)} times in {rel}"
        path.write_text(clean.replace(old, new))
        t0 = time.perf_counter()
        try:
            verdict, where = _run(args.scratch, tests, args.timeout)
        finally:
            path.write_text(clean)
        wall = time.perf_counter() - t0
        print(f"{name:24s} {verdict:10s} {where} ({wall:.0f} s)", flush=True)
        rows.append((name, term, what, rel, " ".join(t.split("/")[-1] for t in tests), verdict, where, wall))
    verdict, where = _run(args.scratch, sorted({t for m in todo for t in m[6]}), args.timeout)
    lines = [
        "Produced by `ICESPH_THREADS=1 .venv/bin/python tests/mutation_check.py`.",
        "",
        "Each physics term of the step, of the resistance estimates, of the resistance window's error and of the breaking pattern's measures mutated "
        "once at a time in a copy of the source (a sign flip, a factor of two or a wrong power), the listed test "
        "files run with `pytest -x`, the copy restored. `caught` names the first test that "
        "failed; `survived` means every listed test passed with the mutation in place.",
        "",
        "Unmutated copy, all the listed files: " + ("all pass" if verdict == "survived" else f"{verdict} {where}"),
        "",
        "| mutation | term | what | file | tests run | result | first failing test | wall [s] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, term, what, rel, tests, v, w, wall in rows:
        lines.append(f"| {name} | {term} | {what} | {rel} | {tests} | {v} | {w} | {wall:.0f} |")
    survivors = [r[0] for r in rows if r[5] != "caught"]
    lines += ["", f"Survivors: {', '.join(survivors) if survivors else 'none'}."]
    if not args.only:
        out = ROOT / "docs" / "results" / "mutations.md"
        out.write_text("\n".join(lines) + "\n")
        print(f"wrote {out}")
    else:
        print("\n".join(lines))
    return 1 if survivors else 0


if __name__ == "__main__":
    raise SystemExit(main())
