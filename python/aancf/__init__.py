"""aancf: adaptive ANCF cables from Python.

    import aancf
    s = aancf.Scenario.from_file("examples/scenarios/falling_cable.toml").with_overrides({"cable.elements": 24})
    r = s.run()                        # aancf-run's files, as numpy tables: r.history["tip_y"]
    sim = s.simulation(); sim.run_to(0.5, observer=lambda sim: print(sim.t, sim.tip))
    aancf.sweep(s, grid={"cable.elements": [12, 24, 48]}, store="sweeps/elements")   # on Dask

Units are SI throughout. The compiled core (aancf._aancf) releases the GIL while it integrates.
"""
from . import _aancf
from ._errors import ScenarioError, StepFailure
from . import model
from .convergence import convergence
from .model import Model, modes, solve_static
from .result import Result, Table
from .scenario import Scenario
from .simulation import Simulation
from .sweep import SweepResult, sweep

__version__ = _aancf.version

__all__ = ["Scenario", "Result", "Table", "Simulation", "ScenarioError", "StepFailure", "sweep", "SweepResult",
           "convergence", "model", "Model", "solve_static", "modes", "__version__"]
