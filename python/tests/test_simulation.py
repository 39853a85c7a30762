"""The stepped Simulation: the same states as aancf-run's run of the scenario, observers at the output times."""
import numpy as np
import pytest

import aancf
from conftest import short_falling_cable


def test_run_to_calls_the_observer_at_output_times_and_matches_the_program():
    scenario = short_falling_cable()
    sim = scenario.simulation()
    seen = []
    sim.run_to(0.05, observer=lambda s: seen.append((s.t, s.tip.copy())))
    np.testing.assert_allclose([t for t, _ in seen], [0.01, 0.02, 0.03, 0.04, 0.05], rtol=0, atol=1e-12)
    history = scenario.run().history
    # the same steps as the program's run loop: the tip to the 12 digits history.csv prints
    for (t, tip), row in zip(seen, range(1, 6)):
        assert history["t"][row] == pytest.approx(t, abs=1e-12)
        np.testing.assert_allclose(tip, [history["tip_x"][row], history["tip_y"][row]], rtol=1e-10, atol=1e-13)
    assert sim.elements == 6 and sim.nodes.shape == (7, 2)
    np.testing.assert_allclose(sim.nodes[-1], sim.tip, rtol=0, atol=0)
    np.testing.assert_allclose(sim.node_s, np.linspace(0, 3, 7), rtol=0, atol=1e-15)
    assert sim.counters["steps"] == 220  # 200 steps of 2.5e-4 s, the first as the start ramp's 21


def test_step_advances_by_dt_and_equals_run_to():
    scenario = short_falling_cable()
    stepped, whole = scenario.simulation(), scenario.simulation()
    for _ in range(40):
        stepped.step()
    whole.run_to(0.01)
    assert stepped.t == pytest.approx(0.01, abs=1e-15)
    np.testing.assert_allclose(stepped.q, whole.q, rtol=1e-12, atol=1e-15)


def test_a_simulation_needs_a_dynamic_analysis():
    statics = aancf.Scenario.from_file(str(__import__("conftest").SCENARIOS / "cantilever_tip_force.toml"))
    with pytest.raises(aancf.ScenarioError, match="dynamic"):
        statics.simulation()
