"""The objects layer: a model built in Python is the scenario file it spells (the same canonical text, the same
results), and the analyses give the analytic answers."""
import math

import numpy as np
import pytest

import aancf
from aancf.model import Adaptivity, Cable, Dynamic, Load, Model, Output, Support, modes, solve_static
from conftest import SCENARIOS


def cantilever():
    return Model(Cable(length=1.0, elements=8, EA=1e7, EI=100.0, rhoA=1.0), supports=[Support.clamped("start")])


def test_modes_of_a_model_are_the_shipped_scenarios_and_euler_bernoulli_s():
    result = modes(cantilever(), count=4)
    shipped = aancf.Scenario.from_file(str(SCENARIOS / "clamped_modes.toml"))
    assert cantilever().scenario(aancf.model.Modes(4)).canonical_text == shipped.canonical_text
    assert result.result["frequencies"] == shipped.run().result["frequencies"]
    # Euler-Bernoulli cantilever: omega_1 = (1.8751041)^2 sqrt(EI / (rhoA L^4)); 8 cubic elements are fourth order,
    # 1e-5 of it here (docs/SCENARIOS.md: the shipped test's bound)
    omega_1 = 1.87510406871196**2 * math.sqrt(100.0 / 1.0)
    assert result.result["frequencies"][0] == pytest.approx(omega_1, rel=1e-5)
    assert result.modes is not None and set(np.unique(result.modes["mode"])) == {1, 2, 3, 4}


def test_solve_static_of_a_model_is_the_cantilever_scenario():
    model = Model(Cable(length=2.0, elements=16, EA=1e6, EI=833.3333333333333, rhoA=78.0),
                  supports=[Support.clamped("start")], loads=[Load.point_force("end", [0.0, -2083.3333333333333])])
    result = solve_static(model, load_steps=1, tolerance=1e-12)
    shipped = aancf.Scenario.from_file(str(SCENARIOS / "cantilever_tip_force.toml")).run()
    assert result.ok and result.result["tip"] == shipped.result["tip"]


def test_a_dynamic_model_steps_as_its_scenario_file():
    cable = Cable(length=3.0, elements=6, E=2e9, d=0.01, rho=7800.0, damping=0.1, axial_strain="green",
                  curvature="geometric", gauss=[5, 3])
    model = Model(cable, supports=[Support.clamped("start")], gravity=[0.0, -9.81],
                  analysis=Dynamic(t_end=0.05, dt=2.5e-4, alpha=-0.1, output_every=0.01),
                  output=Output(snapshots=[0.05]))
    file = aancf.Scenario.from_file(str(SCENARIOS / "falling_cable.toml")).with_overrides(
        {"analysis.t_end": 0.05, "output.snapshots": [0.05]})
    assert model.scenario().key == file.key
    a, b = model.simulation(), file.simulation()
    a.run_to(0.05)
    b.run_to(0.05)
    np.testing.assert_array_equal(a.q, b.q)


def test_a_model_s_errors_name_the_key():
    bad = Model(Cable(length=-1.0, elements=4, EA=1.0, EI=1.0, rhoA=1.0), supports=[Support.clamped("start")])
    with pytest.raises(aancf.ScenarioError) as error:
        bad.scenario(aancf.model.Static())
    assert error.value.key == "cable.length"
    with pytest.raises(ValueError, match="analysis"):
        cantilever().scenario()
    preset = Adaptivity.recommended(1e-3)
    assert preset.keys == {"preset": "recommended", "tolerance": 1e-3}
