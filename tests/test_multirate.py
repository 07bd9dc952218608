"""The ice's steps inside the water's (``[water] ice_substeps``, :mod:`icesph.integration.multirate`).

References: the step lengths from the two phases' Courant limits (closed form); the floe's added mass, the
sharper of the coupling's dynamic checks, held to the same reference and bar as the single-rate run
(tests/test_water_phase.py) with the ice taking four steps within each of the water's (the flexural-gravity
period at k = 1, 2 to 3 and 4 is a study: ``icesph study flexural-wave substeps``); a resumed sub-stepped
run goes on bit for bit.
"""

import math

import numpy as np
import pytest

from icesph.cases.registry import case_module, quick_overrides
from icesph.config import load_case
from icesph.errors import CaseError, OutputError
from icesph.integration.multirate import time_steps
from icesph.run import Simulation, run_case


def _quick(name, extra=()):
    return load_case(name, quick_overrides(name) + list(extra))


def test_the_steps_come_from_the_two_phases_courant_limits():
    cfg = _quick("flexural-wave")
    model, *_ = Simulation.model_of(cfg)
    ice = 0.6 * model.smoothing_length / model.material.p_wave_speed  # numerics.cfl = 0.6
    water = 0.25 * model.water.smoothing_length / model.water.material.sound_speed  # water.cfl = 0.25
    assert time_steps(model, 0.6, 0.0, 0.25, 1) == (min(ice, water), 1)
    dt, k = time_steps(model, 0.6, 0.0, 0.25, "auto")
    assert k == math.ceil(water / ice) and k >= 2 and dt == water  # the fewest ice steps that fit
    assert dt / k <= ice
    assert time_steps(model, 0.6, 0.0, 0.25, 4) == (min(water, 4 * ice), 4)
    # where the water's step is the shorter (a stiff sound speed), one step for both
    assert time_steps(model, 6.0, 0.0, 0.25, "auto") == (water, 1)


def test_a_run_takes_the_ice_s_steps_within_the_water_s():
    sim = Simulation(_quick("flexural-wave", ["water.ice_substeps=4"]))
    assert sim.substeps == 4 and sim.solver.sub_dt == pytest.approx(sim.dt / 4, rel=1e-15)
    step = sim.state.step.numpy()[0]
    sim.advance(3)
    assert sim.state.step.numpy()[0] - step == 12  # the step counter counts the ice's steps: time = count dt / k


@pytest.mark.parametrize("value, words", [
    ("0", "water.ice_substeps = 0"),
    ("'fast'", "water.ice_substeps = 'fast'"),
    ("65", "water.ice_substeps = 65"),
])
def test_a_bad_ice_substeps_is_refused_naming_the_key(value, words):
    with pytest.raises(CaseError) as e:
        load_case("flexural-wave", [f"water.ice_substeps={value}"])
    assert words in str(e.value) and "\n" not in str(e.value).strip(), str(e.value)


@pytest.mark.slow
def test_a_floe_pushed_down_carries_the_water_s_added_mass_with_the_ice_sub_stepped(tmp_path):
    # the water's force on the floe is held over the ice's four steps: a coupling that dropped it between the
    # water's steps, or gave the water the floe's start positions, would miss the added mass
    cfg = _quick("added-mass", ["water.ice_substeps=4"])
    res = run_case(cfg, tmp_path / "run", progress=False, plots=False, log=lambda *a: None)
    checks = case_module("added-mass").check(tmp_path / "run", res.series, cfg)
    assert all(c.passed for c in checks), [(c.name, c.measured, c.reference) for c in checks]


def test_a_resumed_sub_stepped_run_continues_bit_for_bit():
    # what the ice's steps between the water's read, the water's force held from its last step, is carried
    cfg = _quick("flexural-wave", ["water.ice_substeps=3"])
    straight, first = Simulation(cfg), Simulation(cfg)
    straight.advance(60)
    first.advance(40)
    resumed = Simulation(cfg)
    resumed.restore(first.checkpoint_arrays(), first.checkpoint_meta())
    resumed.advance(20)
    a, b = straight.state.to_numpy(), resumed.state.to_numpy()
    assert np.abs(a["particle_x"] - straight.model.particle_x0.numpy()).max() > 0.0
    for key in a:
        assert np.array_equal(a[key], b[key]), key
    with pytest.raises(OutputError, match="ice_substeps"):
        Simulation(_quick("flexural-wave", ["water.ice_substeps=2"])).restore(first.checkpoint_arrays(),
                                                                              first.checkpoint_meta())
