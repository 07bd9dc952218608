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
        assert cfg.setup.kind == name


def test_cli_prints_one_line_without_traceback(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "icesph.cli", "run", "oscillating-plate", "--set", "material.density=-1",
         "--out", str(tmp_path / "o")],
        capture_output=True, text=True, timeout=120,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    lines = [line for line in proc.stderr.splitlines() if line.strip() and "CUDA" not in line]
    assert len(lines) == 1 and "material.density = -1" in lines[0], proc.stderr
    assert not (tmp_path / "o").exists()  # stopped before any work


def test_cli_bad_set_syntax(capsys):
    assert main(["run", "oscillating-plate", "--set", "nonsense"]) == 2
    assert "key.path=value" in capsys.readouterr().err
