"""Shared set-up: the built module and the silt command line, both from the build folder.

ctest runs these with PYTHONPATH=build/python and SILT_BINARY=build/silt; by hand:
    PYTHONPATH=build/python SILT_BINARY=build/silt python3 -m pytest python/tests
"""
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
SILT = os.environ.get("SILT_BINARY", str(REPO / "build" / "silt"))

# A small sand-and-water scene: the first run at a coarse spacing, four frames.
SMALL = {"simulation.particleSpacing": 0.01, "simulation.endTime": 0.1}


def small_overrides_cli():
    return [arg for path, value in SMALL.items() for arg in ("--set", f"{path}={value}")]


@pytest.fixture(scope="session")
def repo():
    return REPO


@pytest.fixture(scope="session")
def cli_run(tmp_path_factory):
    """The CLI's run of the small scene, on 2 threads: its output folder."""
    out = tmp_path_factory.mktemp("cli") / "run"
    subprocess.run([SILT, "run", str(REPO / "scenes" / "first_run.json"), "-o", str(out), "--threads", "2", "-q",
                    "--no-preview", *small_overrides_cli()], check=True)
    return out


def cli(*args):
    """Runs the silt command line; returns (exit code, stderr)."""
    done = subprocess.run([SILT, *args], capture_output=True, text=True)
    return done.returncode, done.stderr
