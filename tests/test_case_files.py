"""Strict case files: every kind of bad input stops before any work with one message naming key and value."""

import subprocess
import sys

import pytest

from icesph.cases.registry import CASES, case_path
from icesph.cli import main
from icesph.config import load_case
from icesph.errors import CaseError

BAD = [
    (["material.density=-1000.0"], "material.density = -1000.0", "greater than 0"),
    (["numerics.spacing=-0.002"], "numerics.spacing = -0.002", "greater than 0"),
    (["numerics.spacing=0"], "numerics.spacing = 0", "greater than 0"),
    (["material.poisson_ratio=0.5"], "material.poisson_ratio = 0.5", "less than 0.5"),
    (["material.poisson_ratio=-1.0"], "material.poisson_ratio = -1.0", "greater than -1"),
    (["time.end_time=-1.0"], "time.end_time = -1.0", "greater than or equal to 0"),
    (["time.end_time=nan"], "time.end_time = nan", "finite"),
    (["time.end_time=inf"], "time.end_time = inf", "finite"),
    (['material.density="heavy"'], "material.density = 'heavy'", "valid number"),
    (["material.density=heavy"], "material.density = 'heavy'", "valid number"),
    (["numerics.artificial_stress_exponent=4.5"], "numerics.artificial_stress_exponent = 4.5", "integer"),
    (["numerics.kernel_correction=1"], "numerics.kernel_correction = 1", "boolean"),
    (["setup.lenght=0.2"], "setup.lenght = 0.2", "unknown key"),
    (["solver.cfl=0.3"], "solver = ", "unknown key"),
    (['numerics.precision="float16"'], "numerics.precision = 'float16'", "float64"),
    (['setup.kind="bridge"'], "setup.kind = 'bridge'", "oscillating-plate"),
    (["case.dimension=4"], "case.dimension = 4", "2 or 3"),
    (['case.name=""'], "case.name = ''", "at least 1"),
    (["material=3"], "material = 3", "dictionary"),
]


@pytest.mark.parametrize("overrides,key,expected", BAD)
def test_bad_input_names_key_value_and_expectation(overrides, key, expected):
    with pytest.raises(CaseError) as e:
        load_case("oscillating-plate", overrides)
    msg = str(e.value)
    assert key in msg and expected.lower() in msg.lower(), msg


def test_missing_key(tmp_path):
    text = case_path("cantilever").read_text()
    bad = tmp_path / "c.toml"
    bad.write_text(text.replace("tip_load = -1000.0", ""))
    with pytest.raises(CaseError, match=r"setup.tip_load: required key is missing"):
        load_case(bad)


def test_not_toml_and_not_a_file(tmp_path):
    bad = tmp_path / "c.toml"
    bad.write_text("[case\nname = 1")
    with pytest.raises(CaseError, match="not valid TOML"):
        load_case(bad)
    with pytest.raises(CaseError, match="no such file"):
        load_case(tmp_path / "missing.toml")


def test_shipped_cases_are_valid():
    for name in CASES:
        cfg = load_case(name)
        assert cfg.case.name == name and name.startswith(cfg.setup.kind)


def test_cli_prints_one_line_without_traceback(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "icesph.cli", "run", "oscillating-plate", "--set", "material.density=-1",
         "--out", str(tmp_path / "o")],
        capture_output=True, text=True, timeout=120,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "material.density = -1" in lines[0], proc.stderr
    assert not (tmp_path / "o").exists()  # stopped before any work


def test_cli_error_in_a_set_value_names_the_argument_not_the_case_file(capsys):
    # the shipped case file is not wrong: the message names the --set argument (or --end-time) as typed
    assert main(["run", "oscillating-plate", "--set", "numerics.spacing=abc"]) == 2
    err = capsys.readouterr().err
    assert err == "error: --set numerics.spacing=abc: numerics.spacing = 'abc': input should be a valid number\n"
    assert main(["run", "oscillating-plate", "--end-time", "nan", "--set", "material.density=-1"]) == 2
    err = capsys.readouterr().err
    assert str(case_path("oscillating-plate")) not in err
    assert "--set material.density=-1: material.density = -1: input should be greater than 0" in err
    assert "--end-time nan: time.end_time = nan: expected a finite number" in err


def test_error_in_the_case_file_still_names_the_file(tmp_path, capsys):
    bad = tmp_path / "c.toml"
    bad.write_text(case_path("cantilever").read_text().replace("tip_load = -1000.0", "tip_load = 'x'"))
    assert main(["run", str(bad), "--set", "material.density=-1"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: {bad}:"), err
    assert "\n  setup.tip_load = 'x'" in err and "\n  --set material.density=-1: material.density = -1" in err


def test_cli_bad_set_syntax(capsys):
    assert main(["run", "oscillating-plate", "--set", "nonsense"]) == 2
    assert "key.path=value" in capsys.readouterr().err


ICE = "three-point-bending"
BAD_ICE = [
    (["material.friction_angle_deg=90.0"], "material.friction_angle_deg = 90.0", "less than 90"),
    (["material.friction_angle_deg=0.0"], "material.friction_angle_deg = 0.0", "greater than 0"),
    (["material.dilatancy_angle_deg=40.0"], "material.dilatancy_angle_deg = 40.0", "<= material.friction_angle_deg"),
    (["material.residual_cohesion=1.0e6"], "material.residual_cohesion = 1000000.0", "<= the initial cohesion"),
    (["material.softening_modulus=-1.0"], "material.softening_modulus = -1.0", "greater than or equal to 0"),
    (["material.cohesion=-1.0"], "material.cohesion = -1.0", "greater than 0"),
    (['material.model="steel"'], "material.model = 'steel'", "'elastic', 'drucker-prager'"),
    (['material.yield_matching="outer"'], "material.yield_matching = 'outer'", "'paper' or 'plane-strain'"),
    (["setup.load_speed=0.0"], "setup.load_speed = 0.0", "greater than 0"),
    (["setup.span=0.8"], "setup.span = 0.8", "less than setup.length"),
]


@pytest.mark.parametrize("overrides,key,expected", BAD_ICE)
def test_bad_ice_input_names_key_value_and_expectation(overrides, key, expected, tmp_path):
    from icesph.run import Simulation

    with pytest.raises(CaseError) as e:
        Simulation(load_case(ICE, overrides))  # some checks need the geometry: still before any stepping
    msg = str(e.value)
    assert key in msg and expected.lower() in msg.lower(), msg


def _with_body(tmp_path, body: str):
    text = case_path("cantilever").read_text() + "\n" + body
    path = tmp_path / "c.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    "body,expected",
    [
        ('[[bodies]]\nname = "wall"\n[bodies.shape]\ntype = "cube"\n', "bodies.0.shape.type = 'cube'"),
        ('[[bodies]]\nname = "wall"\n[bodies.shape]\ntype = "disc"\ncenter = [0, 0, 0]\nradius = -1.0\n',
         "bodies.0.shape.radius = -1.0"),
        ('[[bodies]]\nname = "wall"\nmotion = [[0.0, 0, 0, 0], [0.0, 1, 0, 0]]\n[bodies.shape]\ntype = "box"\n'
         'lo = [0, 0, 0]\nhi = [1, 1, 0]\n', "times [0.0, 0.0] must increase"),
        ('[[bodies]]\nname = "2wall"\n[bodies.shape]\ntype = "box"\nlo = [0, 0, 0]\nhi = [1, 1, 0]\n',
         "bodies.0.name = '2wall'"),
        ('[[bodies]]\nname = "wall"\n[bodies.shape]\ntype = "box"\nlo = [0, 0, 0]\nhi = [1, 1, 0]\n'
         'contact = "sticky"\n', "bodies.0.shape.contact"),
    ],
)
def test_bad_bodies_are_named(tmp_path, body, expected):
    with pytest.raises(CaseError) as e:
        load_case(_with_body(tmp_path, body))
    assert expected in str(e.value), str(e.value)


def test_a_body_too_small_for_the_spacing_is_an_error(tmp_path):
    from icesph.run import Simulation

    path = _with_body(tmp_path, '[[bodies]]\nname = "pin"\n[bodies.shape]\ntype = "box"\nlo = [3, 0, 0]\n'
                                'hi = [3.001, 0.001, 0]\n')
    with pytest.raises(CaseError, match="bodies.0.shape"):
        Simulation(load_case(path))


def test_fracture_energy_fixes_the_energy_of_a_one_particle_crack_at_any_spacing():
    # Crack band: with material.fracture_energy G_f the softening strain is 2 G_f / ((c0 - c_R) dx), so a band
    # one particle wide that softens from c0 to c_R takes (c0 - c_R) eps_s dx / 2 = G_f per area, whatever dx.
    from icesph.config.loader import parse_case, read_case_table
    from icesph.materials import material_from_config

    table, _ = read_case_table(ICE)
    del table["material"]["softening_modulus"]
    table["material"].update(fracture_energy=2.94, residual_cohesion=1.0e5)
    for dx in (0.004375, 0.00875, 0.0175):
        table["numerics"]["spacing"] = dx
        mat = material_from_config(parse_case(table).material)
        drop = mat.cohesion - mat.residual_cohesion
        assert 0.5 * drop * mat.softened_strain * dx == pytest.approx(2.94, rel=1e-12)
    table["material"]["softening_strain"] = 0.01
    with pytest.raises(CaseError, match="at most one of softening_modulus, softening_strain and fracture_energy"):
        parse_case(table)
