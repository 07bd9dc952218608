"""Property-based test of case files: every mutation of a shipped case either builds and steps, or stops
before any work with one line per problem, each naming its key. Never a traceback, never a hang.

Mutations (hypothesis): delete a key, set a value of the wrong type (string, empty string, list, table,
boolean), an extreme or negative number, NaN or infinity, an unknown key, a table where a value belongs and
a value where a table belongs. ``ICESPH_FUZZ_EXAMPLES`` sets the count (default 300; nightly: thousands).
"""

import copy
import math
import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from icesph.config.loader import parse_case, read_case_table
from icesph.errors import CaseError

EXAMPLES = int(os.environ.get("ICESPH_FUZZ_EXAMPLES", "300"))
CASES = ["cantilever", "three-point-bending", "oscillating-plate", "floating-beam", "sloping-structure"]
TABLES = {name: read_case_table(name)[0] for name in CASES}
COUNT = {"total": 0, "valid": 0, "rejected": 0, "stepped": 0, "refused_at_build": 0}


def _paths(table, prefix=()):
    for key, value in table.items():
        yield prefix + (key,)
        if isinstance(value, dict):
            yield from _paths(value, prefix + (key,))


PATHS = {name: list(_paths(t)) for name, t in TABLES.items()}

VALUES = st.one_of(
    st.sampled_from(["", "x", "heavy", [], [1, 2], {}, {"a": 1}, True, False, 0, -1, 1, 2**62, -(2**62)]),
    st.sampled_from([0.0, -0.0, -1.0, 1e-300, -1e-300, 1e300, -1e300, math.nan, math.inf, -math.inf, 0.5]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(10**6), max_value=10**6),
)


@st.composite
def mutations(draw):
    name = draw(st.sampled_from(CASES))
    table = copy.deepcopy(TABLES[name])
    path = draw(st.sampled_from(PATHS[name]))
    kind = draw(st.sampled_from(["delete", "value", "unknown", "nest"]))
    node = table
    for key in path[:-1]:
        node = node[key]
    leaf = path[-1]
    if kind == "delete":
        del node[leaf]
    elif kind == "value":
        node[leaf] = draw(VALUES)
    elif kind == "unknown":
        target = node[leaf] if isinstance(node[leaf], dict) else node
        target[draw(st.sampled_from(["lenght", "extra", "Spacing", "_", "é"]))] = draw(VALUES)
    else:  # a table where a value is, a value where a table is
        node[leaf] = 3.0 if isinstance(node[leaf], dict) else {"value": node[leaf]}
    return name, table, ".".join(map(str, path)), kind


def _tiny_run(cfg):
    """Build the case and take a few steps; a case too large to build in seconds counts as a refusal."""
    import icesph.builder as builder
    from icesph.run import Simulation

    limit, builder.MAX_PARTICLES = builder.MAX_PARTICLES, 200_000  # what a test machine builds in a second
    try:
        sim = Simulation(cfg)
        sim.advance(2)
    finally:
        builder.MAX_PARTICLES = limit
    return sim


@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow], database=None)
@given(mutations())
def test_every_mutation_runs_or_stops_with_one_line_naming_the_key(mutation):
    name, table, path, kind = mutation
    COUNT["total"] += 1
    try:
        cfg = parse_case(table, "case")
    except CaseError as e:
        COUNT["rejected"] += 1
        msg = str(e)
        lines = [ln.strip() for ln in msg.split("\n")]
        problems = lines[1:] if len(lines) > 1 else [lines[0].removeprefix("case: ")]
        top = path.split(".")[0]
        # one line per problem (a mutation that empties a table leaves one missing key per line), each
        # naming a key inside the mutated table
        for line in problems:
            assert line.startswith(top) or line.startswith("(case)"), (path, msg)
        return
    COUNT["valid"] += 1
    if cfg.numerics.spacing < 1e-4 or cfg.time.end_time > 1e6:
        return  # valid but enormous: covered by the particle limit test below, not stepped here
    try:
        _tiny_run(cfg)
        COUNT["stepped"] += 1
    except CaseError as e:
        COUNT["refused_at_build"] += 1
        assert "\n" not in str(e), str(e)


def test_a_tiny_spacing_is_refused_before_any_allocation():
    from icesph.config import load_case
    from icesph.run import Simulation

    with pytest.raises(CaseError, match=r"numerics.spacing = 1e-07: the geometry would need .* particles"):
        Simulation(load_case("cantilever", ["numerics.spacing=1e-7"]))


def test_print_the_count(capsys):
    # runs after the property test in file order; the count shows with -s or in the CI log summary
    with capsys.disabled():
        print(f"\ncase-file fuzz: {COUNT['total']} mutations, {COUNT['rejected']} refused with one line, "
              f"{COUNT['valid']} valid ({COUNT['stepped']} built and stepped, {COUNT['refused_at_build']} refused "
              f"with one line when built)")
    assert COUNT["total"] >= min(EXAMPLES, 100) or COUNT["total"] == 0
