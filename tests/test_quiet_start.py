"""What a user sees on the CPU: nothing about CUDA unless a CUDA device is asked for."""

import os
import subprocess
import sys

import pytest
import warp as wp


def _icesph(*args):
    env = {**os.environ, "ICESPH_THREADS": "1"}
    return subprocess.run([sys.executable, "-m", "icesph.cli", *args], capture_output=True, text=True,
                          timeout=300, env=env)


def test_cpu_run_says_nothing_about_cuda(tmp_path):
    # Warp's native start prints "Warp CUDA warning: Could not find or load the NVIDIA CUDA driver..." on a
    # machine without one; a CPU run must not pass that on (on a machine with a GPU there is nothing to hide)
    proc = _icesph("run", "cantilever", "--quick", "--end-time", "0.01", "--out", str(tmp_path / "run"))
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "run" / "timeseries.csv").is_file()
    said = [line for line in (proc.stdout + proc.stderr).splitlines() if "cuda" in line.lower()]
    assert not said, said


@pytest.mark.skipif(wp.get_cuda_device_count() > 0, reason="this machine has a CUDA device")
def test_asking_for_cuda_without_one_says_why_and_what_there_is(tmp_path):
    proc = _icesph("run", "cantilever", "--quick", "--end-time", "0.01", "--out", str(tmp_path / "run"),
                   "--device", "cuda")
    assert proc.returncode == 2
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: device 'cuda' is not available here"), proc.stderr
    assert "available devices: cpu" in lines[0], proc.stderr
