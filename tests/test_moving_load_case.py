"""The moving-load case (``moving-load``, :mod:`icesph.cases.moving_load.case`): a line load that stands on a
floating sheet until it has settled, then accelerates to half the minimum phase speed, water as particles.

* bad set-ups are refused in one line naming the key, before any step: a speed at or above c_min (no steady
  response exists), a strip that would come within 5 l_c of the sheet's end, water that is still being
  settled (its motion relaxed) while the load moves, no time at rest or at speed to measure;
* the quick variant against the closed form of the plate on water of finite depth with the water's inertia
  (:mod:`icesph.water.moving_load`), and its rise over the same run's deflection at rest against the closed
  forms' ratio, which the buoyancy model (the plate's inertia alone) could not meet.
"""

import pytest

from icesph.config import load_case
from icesph.errors import CaseError
from icesph.run import Simulation


@pytest.mark.parametrize("override,words", [
    (["setup.load_speed=1.25"], "setup.load_speed = 1.25: expected below the minimum phase speed c_min = 1.219 m/s"),
    (["setup.load_start_x=-1.2"], "setup.load_start_x = -1.2: expected at least 5 l_c = 0.782 m from the sheet's end"),
    (["time.end_time=6.2"], "time.end_time = 6.2: the load reaches x = 1.153 m, closer than 5 l_c"),
    (["water.settling_time=2.5"], "water.settling_time = 2.5: expected at most setup.move_start = 2.0 s"),
    (["setup.move_start=0.8"], "setup.move_start = 0.8: the load must have risen (load_start + load_ramp = 0.5 s) "
                               "a measure_time (0.5 s) before it moves"),
    (["time.end_time=3.2"], "time.end_time = 3.2: the run must go on a measure_time (0.5 s) after the load has "
                            "reached its speed (move_start + accel_time = 3 s)"),
])
def test_bad_moving_loads_are_refused_in_one_line_naming_the_key(override, words):
    with pytest.raises(CaseError) as e:
        Simulation(load_case("moving-load", override))
    assert words in str(e.value) and "\n" not in str(e.value).strip()
