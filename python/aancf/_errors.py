"""The package's exceptions (raised by the compiled module too)."""


class ScenarioError(ValueError):
    """A scenario that cannot be run: a malformed file, a bad value or override, a model that is not well posed.

    The message is aancf-run's ("<file>:<line>: <key> must be ..."); ``key`` and ``line`` name the key and its line
    where the reader knows them ("" and 0 otherwise; an overridden value has no line).
    """

    def __init__(self, message, key="", line=0):
        super().__init__(message)
        self.key = key
        self.line = line


class StepFailure(RuntimeError):
    """A time step that cannot be completed even with the smallest allowed step (a stepped Simulation)."""
