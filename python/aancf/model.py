"""The objects layer: a cable model built in Python, which becomes a scenario (the library's reader checks it, as
it checks a file: one owner of every rule). Each object is one table of docs/SCENARIOS.md with its keys as keyword
arguments, SI units:

    import aancf
    from aancf.model import Cable, Model, Support, Load, Dynamic, Adaptivity, TimeFunction
    cable = Cable(length=3.0, elements=6, E=2e9, d=0.01, rho=7800.0, damping=0.1, axial_strain="green",
                  curvature="geometric")
    model = Model(cable, supports=[Support.clamped("start")], gravity=[0.0, -9.81],
                  analysis=Dynamic(t_end=3.0, dt=2.5e-4), adaptivity=Adaptivity.recommended(1e-3))
    result = model.run()                   # or model.simulation(), model.scenario()
    aancf.model.solve_static(model), aancf.model.modes(model, count=4)
"""
from .scenario import Scenario


class _Table:
    """One table of a scenario: its keys as given (checked by the reader when the model becomes a scenario)."""

    table = ""

    def __init__(self, **keys):
        self.keys = {k: v for k, v in keys.items() if v is not None}

    def __repr__(self):
        return f"{type(self).__name__}({', '.join(f'{k}={v!r}' for k, v in self.keys.items())})"


class Cable(_Table):
    """[cable]: length [m], elements or nodes [m], the section (EA [N] and EI [N m^2], or E [Pa] with d [m] or with
    A [m^2] and I [m^4]), rhoA [kg/m] or rho [kg/m^3], damping times [s] (damping, or damping_axial and
    damping_bending), the strain measures, gauss, dim, start, direction, stretch, initial_velocity, initial_shape,
    and in water diameter_hydro [m], drag_normal, drag_axial, added_mass_normal, added_mass_axial."""

    table = "cable"


class Water(_Table):
    """[water]: density [kg/m^3], surface [m], current [m/s] (a vector, or rows [height, u_x, u_y(, u_z)])."""

    table = "water"


class Seabed(_Table):
    """[seabed]: height [m], stiffness [Pa/m], damping [Pa s/m], friction (or friction_axial, friction_lateral),
    friction_velocity [m/s]."""

    table = "seabed"


class Output(_Table):
    """[output]: samples, snapshots [s], probes [m], vtk_every [s], sensors [m], envelope."""

    table = "output"


class Adaptivity(_Table):
    """[adaptivity]: the mesh and its policies, as aancf-run's options (docs/SCENARIOS.md): mesh, estimator
    ("bending-angle", "curvature-jump", "recovery"), norm, marker ("threshold", "tolerance", "fraction"), merge
    ("plain", "continuity"), tolerance, phi_max, phi_min, ..."""

    table = "adaptivity"

    @classmethod
    def recommended(cls, tolerance, **keys):
        """The recommended preset: one tolerance [-] sets the space estimator and the time tolerance."""
        return cls(preset="recommended", tolerance=tolerance, **keys)

    @classmethod
    def paper(cls, phi_max=0.05, phi_min=0.02, merge="plain", **keys):
        """The seed paper's bending-angle rule: divide above phi_max, merge below phi_min [rad]."""
        return cls(mesh="adaptive", estimator="bending-angle", phi_max=phi_max, phi_min=phi_min, merge=merge, **keys)


class Analysis(_Table):
    """[analysis]: type ("static", "dynamic", "modes") and its keys."""

    table = "analysis"


def Static(**keys):
    """A static analysis: load_steps, tolerance, max_iterations, min_increment."""
    return Analysis(type="static", **keys)


def Dynamic(t_end, dt, **keys):
    """A dynamic analysis of t_end [s] in steps dt [s] (HHT alpha, output_every [s], newton, time_tolerance [m/s],
    dt_min, dt_max [s], start_from_static)."""
    return Analysis(type="dynamic", t_end=t_end, dt=dt, **keys)


def Modes(count=3, **keys):
    """A modal analysis: count elastic modes, about "reference" or "static"."""
    return Analysis(type="modes", count=count, **keys)


class Support(_Table):
    """[[support]]: at ("start", "end" or a node index), type and its keys."""

    table = "support"

    @classmethod
    def pinned(cls, at):
        return cls(at=at, type="pinned")

    @classmethod
    def clamped(cls, at):
        return cls(at=at, type="clamped")

    @classmethod
    def fixed(cls, at):
        return cls(at=at, type="fixed")

    @classmethod
    def slider(cls, at, coordinate):
        """The node's coordinate ("x", "y", "slope_x", ...) held."""
        return cls(at=at, type="slider", coordinate=coordinate)

    @classmethod
    def prescribed(cls, at, coordinate, value):
        """The coordinate moved by the time function value (f(0) = 0) [m or -]."""
        return cls(at=at, type="prescribed", coordinate=coordinate, value=value)

    @classmethod
    def winch(cls, at, rate=None, **keys):
        """Cable paid out at rate [m/s] (a number or a time function; negative: reeled in); or, with
        tension=T [N] (a number or a time function) and max_rate [m/s] in place of rate, a constant-tension
        winch that pays out and reels in to hold T (tension_tolerance: its relative error at a step's end);
        min_length [m], element_length [m]."""
        return cls(at=at, type="winch", rate=rate, **keys)


class Load(_Table):
    """[[load]]: type and its keys."""

    table = "load"

    @classmethod
    def point_force(cls, at, force, frame=None, time=None):
        """A force [N] at a node, dead or follower, times the time function `time`."""
        return cls(type="point_force", at=at, force=list(force), frame=frame, time=time)

    @classmethod
    def point_mass(cls, at, mass):
        """A point mass [kg] (inertia and weight)."""
        return cls(type="point_mass", at=at, mass=mass)

    @classmethod
    def distributed(cls, intensity, start=None, end=None, time=None):
        """A dead load per reference length [N/m] on [start, end] [m]."""
        return cls(type="distributed", intensity=list(intensity), start=start, end=end, time=time)


class Obstacle(_Table):
    """[[obstacle]]: a rigid circle (plane) or cylinder (space) the cable contacts."""

    table = "obstacle"

    @classmethod
    def circle(cls, center, radius, stiffness, **keys):
        """centre [m] (or a motion), radius [m], stiffness [Pa/m]; damping, friction, friction_velocity,
        angular_velocity [rad/s]."""
        return cls(type="circle", center=center, radius=radius, stiffness=stiffness, **keys)

    @classmethod
    def cylinder(cls, center, axis, radius, stiffness, **keys):
        return cls(type="cylinder", center=center, axis=list(axis), radius=radius, stiffness=stiffness, **keys)


class TimeFunction:
    """The time functions of docs/SCENARIOS.md, as the tables a scenario takes."""

    @staticmethod
    def constant(value=1.0):
        return {"type": "constant", "value": value}

    @staticmethod
    def ramp(start, end, to=1.0, from_=0.0):
        return {"type": "ramp", "start": start, "end": end, "from": from_, "to": to}

    @staticmethod
    def step(at, to=1.0, from_=0.0):
        return {"type": "step", "at": at, "from": from_, "to": to}

    @staticmethod
    def smooth_step(start, end, to=1.0, from_=0.0):
        return {"type": "smooth_step", "start": start, "end": end, "from": from_, "to": to}

    @staticmethod
    def sine(amplitude, period, **keys):
        return dict({"type": "sine", "amplitude": amplitude, "period": period}, **keys)

    @staticmethod
    def table(times, values):
        return {"type": "table", "times": list(times), "values": list(values)}


class Model:
    """A cable with its supports, loads and environment, an analysis, the mesh's adaptivity and the outputs."""

    def __init__(self, cable, supports=(), loads=(), gravity=None, water=None, seabed=None, obstacles=(),
                 analysis=None, adaptivity=None, output=None, name="<model>"):
        self.cable = cable
        self.supports = list(supports)
        self.loads = list(loads)
        self.gravity = gravity
        self.water, self.seabed, self.obstacles = water, seabed, list(obstacles)
        self.analysis = analysis
        self.adaptivity, self.output = adaptivity, output
        self.name = name

    def tables(self, analysis=None):
        """The scenario's tables (Scenario.from_dict's argument)."""
        tables = {}
        if self.gravity is not None:
            tables["gravity"] = list(self.gravity)
        tables["cable"] = dict(self.cable.keys)
        for name in ("water", "seabed", "adaptivity", "output"):
            table = getattr(self, name)
            if table is not None:
                tables[name] = dict(table.keys)
        for name, items in (("support", self.supports), ("load", self.loads), ("obstacle", self.obstacles)):
            if items:
                tables[name] = [dict(item.keys) for item in items]
        analysis = analysis or self.analysis
        if analysis is None:
            raise ValueError("Model: give an analysis (Static(), Dynamic(t_end, dt) or Modes())")
        tables["analysis"] = dict(analysis.keys)
        return tables

    def scenario(self, analysis=None):
        """The model as a checked :class:`aancf.Scenario` (raises aancf.ScenarioError naming the key)."""
        return Scenario.from_dict(self.tables(analysis), self.name)

    def run(self, out=None, **options):
        return self.scenario().run(out=out, **options)

    def simulation(self):
        return self.scenario().simulation()


def solve_static(model, **keys):
    """The static equilibrium of a Model (its analysis replaced by Static(**keys)) or of a scenario whose
    analysis is static: its Result (configuration, reactions, result.json's tip and load factor)."""
    scenario = model.scenario(Static(**keys)) if isinstance(model, Model) else model
    return scenario.run()


def modes(model, count=3, **keys):
    """The modal analysis of a Model (Modes(count, **keys)) or of a scenario: its Result (result["frequencies"]
    [rad/s], the table modes)."""
    scenario = model.scenario(Modes(count, **keys)) if isinstance(model, Model) else model
    return scenario.run()
