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


def test_an_observer_of_every_step():
    sim = short_falling_cable().simulation()
    times = []
    sim.run_to(0.0101, observer=lambda s: times.append(s.t), every_step=True)
    assert len(times) == 41 and times[-1] == pytest.approx(0.0101, abs=1e-15)  # 40 steps of dt and 1e-4 s
    np.testing.assert_allclose(np.diff(times)[:-1], 2.5e-4, rtol=1e-9)


@pytest.mark.parametrize("name, t_end", [("lowering", 3.0), ("tension_winch", 2.5), ("mooring_line_bending", 1.0)])
def test_a_simulation_follows_the_program_with_a_winch_and_an_adaptive_static_start(name, t_end):
    # lowering.toml pays cable out of a winch (its element divides as it grows: 1 m paid out by 3 s), and
    # tension_winch.toml out of a constant-tension one (1.2 m by 2.5 s, its rate found with each step);
    # mooring_line_bending.toml starts on the mesh of its adaptive statics and adapts as its touchdown point moves.
    from conftest import SCENARIOS

    scenario = aancf.Scenario.from_file(str(SCENARIOS / f"{name}.toml")).with_overrides(
        {"analysis.t_end": t_end, "output.envelope": 11} if name == "mooring_line_bending" else
        {"analysis.t_end": t_end})
    history = scenario.run().history
    seen = []
    sim = scenario.simulation()
    sim.run_to(t_end, observer=lambda s: seen.append((s.t, s.elements, s.tip.copy())))
    assert len(seen) == len(history) - 1
    for row, (t, elements, tip) in enumerate(seen, start=1):
        assert t == pytest.approx(history["t"][row], abs=1e-9)
        assert elements == history["elements"][row]
        # the tip to history.csv's 12 printed digits of its largest coordinate
        scale = np.max(np.abs(tip))
        np.testing.assert_allclose(tip, [history["tip_x"][row], history["tip_y"][row]], rtol=0, atol=1e-11 * scale)
    if name in ("lowering", "tension_winch"):
        assert history["elements"][-1] > history["elements"][0]  # the winch divided its element
