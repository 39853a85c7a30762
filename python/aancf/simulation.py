"""A scenario's dynamic analysis as an object that a script steps: the run loop's cable, stepper and mesh of
aancf-run, without its files."""
import numpy as np

from . import _aancf


class Simulation:
    """The dynamic analysis of a :class:`aancf.Scenario` at its initial state (the static equilibrium where the
    scenario starts from one; its initial mesh adapted where the mesh is adaptive).

    ``step()`` advances by the analysis' dt; ``run_to(t, observer)`` integrates to t and calls ``observer(sim)`` at
    the scenario's output times on the way (history.csv's times), not at every step. Positions in m, times in s.
    Each call that integrates releases the GIL.
    """

    def __init__(self, scenario):
        if scenario.analysis != "dynamic":
            from ._errors import ScenarioError

            raise ScenarioError(f"{scenario.origin}: analysis.type is {scenario.analysis!r}: a Simulation steps a "
                                "dynamic analysis (Scenario.run runs the others)", "analysis.type", 0)
        self.scenario = scenario
        self._core = _aancf.make_simulation(scenario.text, scenario.origin, scenario._override_list())
        self.dt = scenario._info["dt"]
        self.t_end = scenario._info["t_end"]
        self._output_times = np.asarray(scenario.output_times, dtype=np.float64)

    @property
    def t(self):
        """The time of the state [s]."""
        return self._core.time

    def step(self):
        """Advances by the analysis' dt (with analysis.time_tolerance, to t + dt in the controller's steps)."""
        self._core.advance_to(self._core.time + self.dt)

    def run_to(self, t, observer=None, every_step=False):
        """Integrates to time t [s]; calls observer(self) at each output time in (now, t], or after every step of
        dt with every_step=True (the last one shortened to end on t)."""
        t = float(t)
        if observer is not None and every_step:
            while self._core.time < t - 1e-9 * self.dt:
                self._core.advance_to(min(self._core.time + self.dt, t))
                observer(self)
            return
        if observer is not None:  # the output times in (now, t], an output time within round-off of t being t
            tolerance, times = 1e-9 * max(1.0, self.t_end), self._output_times
            for time in times[(times > self._core.time + tolerance) & (times <= t + tolerance)]:
                self._core.advance_to(min(float(time), t))
                observer(self)
        self._core.advance_to(t)

    @property
    def nodes(self):
        """Node positions, one row per node [m]."""
        return self._core.nodes

    @property
    def node_s(self):
        """The nodes' arc lengths in the reference configuration [m]."""
        return self._core.node_s

    @property
    def q(self):
        """The nodal coordinates: per node its position and slope r_x [m, -]."""
        return self._core.q

    @property
    def q_dot(self):
        return self._core.q_dot

    @property
    def tip(self):
        """The last node of the initial mesh [m]."""
        return self._core.tip

    @property
    def elements(self):
        return self._core.element_count

    @property
    def counters(self):
        c = self._core.counters
        return {"steps": c.steps, "rejected_steps": c.rejected_steps, "newton_iterations": c.newton_iterations,
                "factorizations": c.factorizations}
