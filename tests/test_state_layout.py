"""The two states of a run share their in-place fields (positions, stress, plastic strain: State.IN_PLACE).

Reference: the same run with two separate states. Every kernel of a step must read and write those fields
at its own particle only; one that read a neighbour's position or stress from them would see some
neighbours already updated (by the serial loop on the CPU, by other threads on a GPU), and the shared run
would leave the separate one.
"""

import numpy as np
import pytest

from icesph.cases.registry import case_module
from icesph.config import load_case
from icesph.run import Simulation
from icesph.state import State


@pytest.mark.parametrize("name,steps,extra", [
    ("icebreaker", 120, []),  # 3D: hull with friction, water, clamps
    ("three-point-bending", 400, ["numerics.artificial_stress_epsilon=0.3"]),  # 2D, artificial stress
    ("floating-plate", 40, []),  # 3D, hourglass control
])
def test_shared_in_place_fields_give_the_separate_states_run_bit_for_bit(name, steps, extra):
    cfg = load_case(name, list(case_module(name).QUICK) + extra)
    shared = Simulation(cfg)
    for field in State.IN_PLACE:
        assert getattr(shared.state, field) is getattr(shared.spare, field)
    separate = Simulation(cfg)
    first = separate.model.state()
    first.copy_from(separate.state)
    separate.state, separate.spare = first, separate.model.state()
    assert separate.state.particle_x is not separate.spare.particle_x
    shared.advance(steps)
    separate.advance(steps)
    a, b = shared.state.to_numpy(), separate.state.to_numpy()
    assert np.abs(a["particle_x"] - shared.model.particle_x0.numpy()).max() > 0.0
    for key in a:
        assert np.array_equal(a[key], b[key]), key
    assert np.array_equal(shared.solver.body_impulse.numpy(), separate.solver.body_impulse.numpy())


def test_steps_run_inside_preserved_leave_the_run_as_it_was():
    # a CUDA graph capture warms up by stepping (Solver.capture); the run must then go on as if it had not
    cfg = load_case("icebreaker", list(case_module("icebreaker").QUICK))
    a, b = Simulation(cfg), Simulation(cfg)
    a.advance(30)
    b.advance(30)
    before = {k: v.copy() for k, v in a.state.to_numpy().items()}  # on the CPU numpy() is a view
    with a.solver.preserved(a.state, a.spare):
        for _ in range(40):  # long enough for the neighbour list to be rebuilt inside
            a.solver.step(a.state, a.spare)
            a.solver.step(a.spare, a.state)
        assert not np.array_equal(a.state.particle_x.numpy(), before["particle_x"])
    for key, value in a.state.to_numpy().items():
        assert np.array_equal(value, before[key]), key
    a.advance(120)
    b.advance(120)
    for key, value in a.state.to_numpy().items():
        assert np.array_equal(value, b.state.to_numpy()[key]), key
    assert np.array_equal(a.solver.body_impulse.numpy(), b.solver.body_impulse.numpy())
