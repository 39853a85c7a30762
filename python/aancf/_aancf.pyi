"""Type stubs of the compiled core aancf._aancf (python/src/aancf_module.cpp). Units SI."""
from typing import Any

import numpy as np
import numpy.typing as npt

version: str

def describe(text: str, origin: str, overrides: list[tuple[str, str]]) -> dict[str, Any]:
    """The checked scenario: canonical (its TOML text after the overrides), analysis, dim, length [m], adaptive, and
    for a dynamic analysis t_end [s], dt [s], output_times [s]. Raises aancf.ScenarioError."""

def run(text: str, origin: str, overrides: list[tuple[str, str]], out: str, quiet: bool, overwrite: bool) -> int:
    """Runs the scenario as aancf-run into the folder out; aancf-run's exit status. Releases the GIL."""

class Counters:
    steps: int
    rejected_steps: int
    newton_iterations: int
    factorizations: int

class CoreSimulation:
    def advance_to(self, t: float) -> None:
        """Integrates to time t [s]. Releases the GIL. Raises aancf.StepFailure."""
    @property
    def time(self) -> float: ...
    @property
    def dim(self) -> int: ...
    @property
    def element_count(self) -> int: ...
    @property
    def q(self) -> npt.NDArray[np.float64]: ...
    @property
    def q_dot(self) -> npt.NDArray[np.float64]: ...
    @property
    def nodes(self) -> npt.NDArray[np.float64]: ...
    @property
    def node_s(self) -> npt.NDArray[np.float64]: ...
    @property
    def tip(self) -> npt.NDArray[np.float64]: ...
    @property
    def counters(self) -> Counters: ...

def make_simulation(text: str, origin: str, overrides: list[tuple[str, str]]) -> CoreSimulation:
    """The scenario's dynamic analysis at its initial state. Raises aancf.ScenarioError."""
