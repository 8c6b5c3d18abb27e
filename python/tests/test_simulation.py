"""grainflow.Simulation: the CLI's results, shapes and dtypes, errors, outputs, the GIL."""

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import grainflow
from conftest import HARD, SOFT


def read_last_dump(folder):
    """(step, positions N×3) of the latest LAMMPS dump frame in `folder`."""
    frames = []
    for path in folder.glob("dump.*.lammpstrj"):
        lines = path.read_text().splitlines()
        step = int(lines[lines.index("ITEM: TIMESTEP") + 1])
        start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
        columns = lines[start - 1].split()[2:]
        rows = [l.split() for l in lines[start:] if l.strip()]
        ix = columns.index("x")
        pos = np.array([[float(r[ix]), float(r[ix + 1]), float(r[ix + 2])] for r in rows])
        frames.append((step, pos))
    assert frames, f"no dump in {folder}"
    return max(frames, key=lambda f: f[0])


def run_cli(binary, scenario, out):
    subprocess.run(
        [binary, "run", str(scenario), "--out", str(out), "--quiet"],
        check=True,
        capture_output=True,
    )


def test_soft_steps_equal_the_cli_bit_for_bit(grainflow_bin, soft_file, tmp_path):
    out = tmp_path / "out"
    run_cli(grainflow_bin, soft_file, out)
    step, cli = read_last_dump(out)
    assert step == 400
    sim = grainflow.Simulation.from_file(soft_file)
    start = sim.positions
    sim.step(400)
    assert sim.step_count == 400
    assert not np.array_equal(sim.positions, start)  # the beads did fall
    assert sim.positions.tobytes() == cli.tobytes()
    summary = json.loads((out / "summary.json").read_text())
    assert summary["steps"] == sim.summary()["steps"] == 400


def test_hard_run_equals_the_cli_bit_for_bit(grainflow_bin, hard_file, tmp_path):
    out = tmp_path / "out"
    run_cli(grainflow_bin, hard_file, out)
    step, cli = read_last_dump(out)
    sim = grainflow.Simulation.from_file(hard_file)
    assert sim.engine == "hard"
    assert sim.run() is False  # no until_steady: it runs to the end
    assert sim.time == pytest.approx(2.0)
    assert sim.step_count == step > 100
    assert sim.positions.tobytes() == cli.tobytes()


def test_shapes_and_dtypes_soft():
    sim = grainflow.Simulation.from_toml(SOFT)
    sim.step(300)
    n = len(sim)
    assert n == 60 and sim.engine == "soft"
    for name in ("positions", "velocities", "angular_velocities", "forces"):
        a = getattr(sim, name)
        assert a.shape == (n, 3) and a.dtype == np.float64, name
    for name in ("radii", "masses"):
        a = getattr(sim, name)
        assert a.shape == (n,) and a.dtype == np.float64, name
    assert sim.ids.dtype == np.uint64 and sorted(sim.ids) == list(range(n))
    assert ((sim.radii >= 0.5e-3) & (sim.radii <= 0.7e-3)).all()
    rho = sim.masses / (4 / 3 * np.pi * sim.radii**3)
    np.testing.assert_allclose(rho, 2500.0, rtol=1e-12)
    s = sim.sample()
    assert s["pressure_kinetic"].shape == (3, 3) and s["pressure_contact"].shape == (3, 3)
    assert s["temperature"] > 0 and s["rotational_temperature"] >= 0
    assert s["collision_frequency"] is None
    thermo = sim.thermo()
    assert {"step", "time", "temperature"} <= set(thermo)
    assert all(c.dtype == np.float64 and len(c) == len(thermo["time"]) for c in thermo.values())
    np.testing.assert_array_equal(thermo["step"], np.arange(0, 301, 50))
    c = sim.contacts
    m = len(c["a"])
    assert c["a"].dtype == c["b"].dtype == np.uint64
    assert c["branch"].shape == c["force"].shape == (m, 3) and c["overlap"].shape == (m,)
    if m:
        # The branch vector joins the two centres (no periodic wrap in z, where beads touch).
        d = sim.positions[c["b"]] - sim.positions[c["a"]]
        np.testing.assert_allclose(c["branch"][:, 2], d[:, 2], atol=1e-12)
        assert (c["overlap"] > 0).all()


def test_pressure_volumes_sum_to_the_box_tensor():
    # The default bed's box (DEFAULT_SCENARIO): 15 × 15 × 45 mm.
    volume = 0.015 * 0.015 * 0.045
    sim = grainflow.Simulation.from_toml(SOFT)
    sim.step(400)
    w = sim.pressure_volumes
    assert w.shape == (len(sim), 3, 3) and w.dtype == np.float64
    s = sim.sample()
    box = (s["pressure_kinetic"] + s["pressure_contact"]) * volume
    np.testing.assert_allclose(w.sum(axis=0), box, rtol=1e-9, atol=1e-12 * abs(box).max())
    assert grainflow.Simulation.from_toml(HARD).pressure_volumes is None


def test_hard_engine_state_and_sample():
    sim = grainflow.Simulation.from_toml(HARD)
    assert len(sim) == 125
    # Between two of its own samples (every 0.25), so this one spans 0.1 of impulses.
    sim.advance_to(0.6)
    assert sim.time == pytest.approx(0.6)
    assert sim.step_count > 0
    assert len(sim.contacts["a"]) == 0
    s = sim.sample()
    assert s["span"] == pytest.approx(0.1)
    assert s["coordination"] is None and s["collision_frequency"] > 0
    # Sheared along x with gradient along y: the shear stress P_xy is negative (eq. 25.6).
    assert (s["pressure_kinetic"] + s["pressure_contact"])[0, 1] < 0
    assert sim.summary()["engine"] == "hard"


def test_scenario_error_carries_the_message(tmp_path):
    bad = SOFT.replace("restitution = 0.7", "restitution = 1.2")
    assert bad != SOFT
    with pytest.raises(grainflow.ScenarioError) as err:
        grainflow.Simulation.from_toml(bad, name="bad.toml")
    msg = str(err.value)
    assert "bad.toml" in msg and "interactions[0].normal.restitution" in msg and "1.2" in msg
    assert isinstance(err.value, ValueError)
    path = tmp_path / "typo.toml"
    path.write_text(SOFT.replace("timestep =", "time_step ="))
    with pytest.raises(grainflow.ScenarioError, match="typo.toml"):
        grainflow.Simulation.from_file(path)
    with pytest.raises(OSError):
        grainflow.Simulation.from_file(tmp_path / "missing.toml")


def test_from_dict_equals_from_toml():
    d = {
        "run": {"engine": "soft", "timestep": 2e-7, "steps": 30, "seed": 1},
        "output": {"thermo_every": 10},
        "domain": {
            "lo": [0.0, 0.0, 0.0],
            "hi": np.array([0.01, 0.01, 0.01]),
            "periodic": [False, False, False],
            "gravity": (0.0, 0.0, 0.0),
            "wall_material": "glass",
        },
        "materials": [
            {"name": "glass", "density": 2500.0, "youngs_modulus": 6.3e10, "poisson_ratio": 0.23}
        ],
        "interactions": [
            {
                "materials": ["glass", "glass"],
                "normal": {"model": "hertz", "restitution": 0.8},
                "tangential": {"model": "none"},
            }
        ],
        "particles": [
            {
                "kind": "list",
                "material": "glass",
                "spheres": [
                    {"pos": [0.003999, 0.005, 0.005], "vel": [0.5, 0, 0], "diameter": 2e-3},
                    {"pos": [0.006, 0.005, 0.005], "vel": [-0.5, 0, 0], "diameter": 2e-3},
                ],
            }
        ],
    }
    sim = grainflow.Simulation.from_dict(d)
    sim.step(30)
    # The spheres overlap by 1 µm at the start and push apart.
    assert sim.velocities[0, 0] < 0.5
    d["interactions"][0]["normal"]["restitution"] = -1
    with pytest.raises(grainflow.ScenarioError, match=r"<dict>.*normal\.restitution"):
        grainflow.Simulation.from_dict(d)
    d["interactions"][0]["normal"]["restitution"] = object()
    with pytest.raises(grainflow.ScenarioError, match="interactions"):
        grainflow.Simulation.from_dict(d)


def test_setters():
    sim = grainflow.Simulation.from_toml(SOFT)
    x = sim.positions
    x[:, 2] += 1e-3
    sim.set_positions(x)
    np.testing.assert_array_equal(sim.positions, x)
    v = np.zeros((len(sim), 3))
    v[:, 0] = 0.1
    sim.set_velocities(v.tolist())  # any array-like
    np.testing.assert_array_equal(sim.velocities, v)
    with pytest.raises(grainflow.ScenarioError, match="one per sphere: 60"):
        sim.set_positions(x[:-1])
    with pytest.raises(grainflow.ScenarioError, match="N×3"):
        sim.set_velocities(np.zeros((60, 2)))
    x[0, 0] = np.nan
    with pytest.raises(grainflow.ScenarioError, match="finite"):
        sim.set_positions(x)


def test_save_load_continues_bit_for_bit(tmp_path):
    a = grainflow.Simulation.from_toml(SOFT)
    a.step(150)
    a.save(tmp_path / "state.bin")
    b = grainflow.Simulation.load(tmp_path / "state.bin")
    assert not list(tmp_path.glob("*.tmp*"))
    a.step(150)
    b.step(150)
    assert a.positions.tobytes() == b.positions.tobytes()
    assert a.velocities.tobytes() == b.velocities.tobytes()
    (tmp_path / "junk.bin").write_bytes(b"not a checkpoint")
    with pytest.raises(grainflow.ScenarioError, match="junk.bin"):
        grainflow.Simulation.load(tmp_path / "junk.bin")


def test_outputs(tmp_path):
    sim = grainflow.Simulation.from_toml(SOFT)
    sim.step(10)
    sim.write_vtk(tmp_path / "a.vtu")
    sim.write_dump(tmp_path / "dump.10.lammpstrj")
    assert "<VTKFile" in (tmp_path / "a.vtu").read_text()
    step, pos = read_last_dump(tmp_path)
    assert step == 10 and pos.tobytes() == sim.positions.tobytes()


def test_run_releases_the_gil():
    sim = grainflow.Simulation.from_toml(SOFT.replace("steps = 400 ", "steps = 60000 "))
    count = 0
    stop = threading.Event()

    def spin():
        nonlocal count
        while not stop.is_set():
            count += 1
            time.sleep(0.0005)

    thread = threading.Thread(target=spin)
    thread.start()
    time.sleep(0.01)
    before = count
    start = time.perf_counter()
    sim.run()
    elapsed = time.perf_counter() - start
    during = count - before
    stop.set()
    thread.join()
    assert sim.step_count == 60000
    # Holding the GIL through run() would freeze the counter (at most a couple of ticks at
    # the chunk boundaries); released, it ticks about every 0.5 ms.
    assert elapsed > 0.05, "the run is too short to tell"
    assert during > 0.1 * elapsed / 0.0005, (during, elapsed)


def test_no_memory_growth_over_many_short_runs():
    import resource

    text = grainflow.DEFAULT_SCENARIO.replace("count = 1500", "count = 200").replace(
        "time = 0.2 ", "steps = 5 "
    )

    def short_runs(k):
        for _ in range(k):
            sim = grainflow.Simulation.from_toml(text)
            sim.run()
            _ = sim.positions, sim.thermo(), sim.sample(), sim.summary(), sim.contacts

    short_runs(100)  # warm-up: allocator pools, numpy, lazily built types
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    short_runs(1000)
    after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    # ru_maxrss is in KiB on Linux. One of these simulations with its arrays holds about
    # 220 KiB (measured by keeping 200 of them), so leaking one per run would add ~220 MiB.
    assert after - before < 20 * 1024, (before, after)


def test_ctrl_c_stops_a_run_cleanly(tmp_path):
    # SIGINT comes from outside, as a terminal's Ctrl-C does: the handler only sets a flag,
    # which run() must see between its chunks (with the GIL released during each).
    script = tmp_path / "interrupt.py"
    script.write_text(
        """
import signal
import grainflow
from conftest import SOFT
# Python leaves SIGINT ignored when it starts with it ignored (a background job of a
# script, nohup): this test is of grainflow's handling, so give Ctrl-C its usual meaning.
signal.signal(signal.SIGINT, signal.default_int_handler)
sim = grainflow.Simulation.from_toml(SOFT.replace("steps = 400 ", "steps = 100000000 "))
print("running", flush=True)
try:
    sim.run()
    print("finished")
except KeyboardInterrupt:
    n = sim.step_count
    sim.step(10)  # the state is whole: it goes on
    print("interrupted", n, sim.step_count - n)
"""
    )
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).parent))
    child = subprocess.Popen(
        [sys.executable, str(script)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )
    assert child.stdout.readline().strip() == "running"
    time.sleep(0.5)
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=120)
    assert child.returncode == 0, stderr
    words = stdout.split()
    assert words[0] == "interrupted", stdout
    assert 0 < int(words[1]) < 100_000_000 and int(words[2]) == 10


NEVER_COLLIDE = """
[run]
engine = "hard"
time = 5.0
seed = 1

[output]
thermo_interval = 1.0

[domain]
lo = [0.0, 0.0, 0.0]
hi = [6.0, 6.0, 6.0]
periodic = [true, true, true]

[[materials]]
name = "g"
density = 1.909859317102744

[[particles]]
kind = "list"
material = "g"
spheres = [
  { pos = [1.0, 1.0, 1.0], vel = [1.0, 0.0, 0.0], diameter = 1.0 },
  { pos = [4.0, 3.0, 1.0], vel = [-1.0, 0.0, 0.0], diameter = 1.0 },
]

[hard]
restitution = 1.0
sample_interval = 0.1
"""


def test_hard_steps_that_never_come_stop_at_the_end():
    """Two hard spheres on parallel lines never collide: step returns the steps taken (0)
    at the scenario's end time instead of waiting forever (issue 10)."""
    sim = grainflow.Simulation.from_toml(NEVER_COLLIDE)
    assert sim.step(10) == 0
    assert sim.time == sim.end_time == 5.0
    assert sim.step() == 0
