"""Shared scenarios and the `grainflow` binary for the tests of the Python package."""

import os
import shutil
from pathlib import Path

import pytest

import grainflow

ROOT = Path(__file__).resolve().parents[2]

# The default settling bed, reduced to 60 beads and a fixed number of steps.
SOFT = (
    grainflow.DEFAULT_SCENARIO.replace("count = 1500", "count = 60")
    .replace("time = 0.2 ", "steps = 400 ")
    .replace("thermo_interval = 2e-3", "thermo_every = 50")
    .replace("snapshot_interval = 1e-2", "snapshot_every = 400")
    .replace('formats = ["vtk", "dump"]', 'formats = ["dump"]')
)

# 125 smooth hard spheres (5^3 simple cubic lattice, solid fraction 0.1) in simple shear.
HARD = """
[run]
engine = "hard"
time = 2.0
seed = 3

[output]
thermo_interval = 0.25
snapshot_interval = 2.0
formats = ["dump"]

[domain]
lo = [0.0, 0.0, 0.0]
hi = [8.68185, 8.68185, 8.68185]
periodic = [true, true, true]
shear = { rate = 1.0 }

[[materials]]
name = "grain"
density = 1.909859317102744

[[particles]]
kind = "lattice"
lattice = "sc"
solid_fraction = 0.1
diameter = 1.0
material = "grain"
velocity = { distribution = "gaussian", std = 0.5, zero_momentum = true }

[hard]
operator = "smooth"
restitution = 0.9
sample_interval = 0.25
"""


def binary():
    """The `grainflow` binary: $GRAINFLOW_BIN, else the workspace's target/ builds."""
    env = os.environ.get("GRAINFLOW_BIN")
    if env:
        return env
    for profile in ("release", "debug"):
        path = ROOT / "target" / profile / "grainflow"
        if path.exists():
            return str(path)
    return shutil.which("grainflow")


@pytest.fixture
def grainflow_bin():
    path = binary()
    if path is None:
        pytest.fail(
            "no grainflow binary: build it (cargo build -p grainflow-cli) or set GRAINFLOW_BIN"
        )
    return path


@pytest.fixture
def soft_file(tmp_path):
    path = tmp_path / "soft.toml"
    path.write_text(SOFT)
    return path


@pytest.fixture
def hard_file(tmp_path):
    path = tmp_path / "hard.toml"
    path.write_text(HARD)
    return path
