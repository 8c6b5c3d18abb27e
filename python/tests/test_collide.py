"""grainflow.collide / grainflow.collision: the binary-collision laboratory."""

import math

import numpy as np
import pytest

import grainflow
from conftest import ROOT

STEEL = {"name": "steel", "density": 7800.0, "youngs_modulus": 2.0e11, "poisson_ratio": 0.3}


def test_fig25_3_study_file():
    rows = grainflow.collide(ROOT / "examples/collide/fig25-3_restitution.toml", steps_per_contact=200)
    assert len(rows) == 4 * 19
    constant = [r for r in rows if r["label"] == "linear, K2 constant"]
    # K2 constant: e = sqrt(K1/K2) = 0.9 at every speed (eq. 25.11).
    for r in constant:
        assert r["separated"]
        assert r["restitution"] == pytest.approx(0.9, abs=5e-3)
        assert r["restitution_theory"] == pytest.approx(0.9, abs=1e-9)
    varying = [r for r in rows if r["label"] == "linear, K2 = K0 + S Fmax"]
    e = [r["restitution"] for r in varying]
    # K2 grows with the largest force: e falls from sqrt(K1/K0) = 0.9 towards v^(-1/2) at high
    # speed (eq. 25.11), as its closed form does.
    assert 0.87 < e[0] < 0.9 and e[-1] < 0.2 and all(a > b for a, b in zip(e, e[1:]))
    for r in varying:
        assert r["restitution"] == pytest.approx(r["restitution_theory"], abs=1e-3)
    # Loading along K1: the largest overlap is v sqrt(m*/K1), m* = m/2 for two spheres.
    m_star = 7800.0 * 4 / 3 * math.pi * 0.005**3 / 2
    for r in varying:
        assert r["max_overlap"] == pytest.approx(r["normal_speed"] * math.sqrt(m_star / 1e7), rel=2e-3)
    tr = rows[0]["trace"]
    assert set(tr) == {"time", "overlap", "normal_force", "tangential_force"}
    assert len(tr["time"]) > 50 and tr["normal_force"].dtype == np.float64
    assert tr["overlap"].max() == pytest.approx(rows[0]["max_overlap"], rel=1e-12)


def test_collision_linear_spring_dashpot_closed_form():
    e = 0.8
    r = grainflow.collision(
        {"model": "linear", "stiffness": 1e7, "restitution": e},
        normal_speed=1.0,
        radius=0.005,
        material=STEEL,
        partner="wall",
    )
    assert r["restitution"] == pytest.approx(e, rel=2e-3)
    # Linear spring-dashpot: t_c = pi / sqrt(k/m - (c/2m)^2), with ln e = -pi c/(2 m w).
    m = 7800.0 * 4 / 3 * math.pi * 0.005**3
    w0 = math.sqrt(1e7 / m)
    ln_e = math.log(e)
    tc = math.pi / (w0 / math.sqrt(1 + (ln_e / math.pi) ** 2))
    assert r["contact_time"] == pytest.approx(tc, rel=5e-3)
    assert math.isnan(r["beta"])
    assert r["trace"]["normal_force"].max() > 0


def test_collision_with_friction_gives_beta():
    r = grainflow.collision(
        {"model": "linear", "stiffness": 1e7, "restitution": 0.9},
        {"model": "coulomb", "stiffness": 2.857e6, "friction": 0.1},
        normal_speed=1.0,
        slip_speed=2.0,
        radius=0.005,
        material=STEEL,
    )
    # Gross sliding throughout (tan psi = 2 >> mu): beta = -1 + mu (1 + e) (7/2) / tan psi.
    assert r["tan_incidence"] == pytest.approx(2.0)
    assert r["beta"] == pytest.approx(-1 + 0.1 * 1.9 * 3.5 / 2.0, abs=0.02)


def test_collision_errors_name_the_key():
    with pytest.raises(grainflow.ScenarioError, match="normal.restitution"):
        grainflow.collision(
            {"model": "linear", "stiffness": 1e7, "restitution": 1.5},
            normal_speed=1.0, radius=0.005, material=STEEL,
        )
    with pytest.raises(grainflow.ScenarioError, match="radius"):
        grainflow.collision(
            {"model": "linear", "stiffness": 1e7, "restitution": 0.5},
            normal_speed=1.0, radius=-1.0, material=STEEL,
        )


def test_loop_study():
    rows = grainflow.collide(ROOT / "examples/collide/fig25-6_loops.toml")
    assert rows and all(len(r["displacement"]) == len(r["force"]) > 10 for r in rows)
