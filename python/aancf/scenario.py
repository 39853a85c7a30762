"""Scenarios: aancf-run's TOML files (docs/SCENARIOS.md), read and checked by the library's own reader."""
import hashlib
import os
import shutil
import tempfile
from pathlib import Path

from . import _aancf
from ._toml import toml_document, toml_value
from .result import Result


def override_list(overrides):
    """The overrides {key: value} as the compiled reader takes them: (key, TOML text) pairs."""
    return [(str(key), toml_value(value)) for key, value in overrides.items()]


class Scenario:
    """A checked scenario, possibly with overrides; immutable.

    Every constructor checks the scenario as aancf-run does before it writes anything, and raises
    :class:`aancf.ScenarioError` naming the key and its line.
    """

    def __init__(self, text, origin="<text>", overrides=None):
        self._text = str(text)
        self._origin = str(origin)
        self._overrides = dict(overrides or {})
        self._info = _aancf.describe(self._text, self._origin, self._override_list())

    @classmethod
    def from_file(cls, path):
        """The scenario file at ``path`` (named so in messages and in run.json, as aancf-run names it)."""
        path = os.fspath(path)
        if os.path.isdir(path):
            raise _scenario_error(f"{path}: is a directory, not a scenario file")
        try:
            text = Path(path).read_text(encoding="utf-8")
        except OSError as error:
            raise _scenario_error(f"{path}: cannot be read ({error.strerror})") from None
        return cls(text, path)

    @classmethod
    def from_text(cls, text, name="<text>"):
        """A scenario from its TOML text; ``name`` names it in messages."""
        return cls(text, name)

    @classmethod
    def from_dict(cls, tables, name="<dict>"):
        """A scenario from a dict of its tables: {"cable": {...}, "support": [{...}], "analysis": {...}}."""
        return cls(toml_document(tables), name)

    def with_overrides(self, overrides):
        """A new scenario with values replaced: {"cable.elements": 48, "analysis.dt": 1e-3, "support[0].at": "end"}.

        Keys are dotted paths (``name[k]``: the k-th table of [[name]], from 0); the values are checked as if
        they had been in the file (:class:`aancf.ScenarioError` names the key).
        """
        merged = dict(self._overrides)
        merged.update(overrides)
        return Scenario(self._text, self._origin, merged)

    def _override_list(self):
        return override_list(self._overrides)

    @property
    def text(self):
        """The file's text, without the overrides."""
        return self._text

    @property
    def origin(self):
        return self._origin

    @property
    def overrides(self):
        return dict(self._overrides)

    @property
    def canonical_text(self):
        """The scenario after its overrides in one deterministic TOML form (sorted keys, exact numbers)."""
        return self._info["canonical"]

    @property
    def key(self):
        """A stable hash of the canonical text: the same values give the same key, however written."""
        return hashlib.sha256(self.canonical_text.encode("utf-8")).hexdigest()[:20]

    @property
    def analysis(self):
        """"static", "dynamic" or "modes"."""
        return self._info["analysis"]

    @property
    def dim(self):
        return self._info["dim"]

    @property
    def output_times(self):
        """The times of history.csv's rows of a dynamic analysis [s]."""
        return list(self._info.get("output_times", []))

    def __repr__(self):
        extra = f", overrides={self._overrides!r}" if self._overrides else ""
        return f"Scenario({self._origin!r}, {self.analysis}{extra})"

    def run(self, out=None, overwrite=False, quiet=True):
        """Runs the scenario as aancf-run does and returns its :class:`Result`.

        ``out``: the folder aancf-run would write (kept); None runs into a temporary folder that is removed once
        the result has read it (``Result.save`` writes the same files). A run that fails returns its result with
        ``status`` "failed" and ``error``; a Ctrl-C stops it after a complete step, keeps its files, and raises
        KeyboardInterrupt. Releases the GIL while it runs.
        """
        temporary = None
        if out is None:
            temporary = tempfile.mkdtemp(prefix="aancf-")
            folder = os.path.join(temporary, "run")
        else:
            folder = os.fspath(out)
        try:
            status = _aancf.run(self._text, self._origin, self._override_list(), folder, quiet, overwrite)
            if status == 2:  # another run holds the folder (the other refusals raise before)
                raise _scenario_error(f"--out {folder}: holds another run (pass overwrite=True to replace it)")
            result = Result.load(folder, exit_status=status, in_memory=temporary is not None)
        finally:
            if temporary is not None:
                shutil.rmtree(temporary, ignore_errors=True)
        if status >= 128:
            raise KeyboardInterrupt(f"the run was interrupted (status {status}); its files so far: {folder}")
        return result

    def simulation(self):
        """The dynamic analysis as a :class:`aancf.Simulation` that the caller steps."""
        from .simulation import Simulation

        return Simulation(self)


def _scenario_error(message):
    from ._errors import ScenarioError

    return ScenarioError(message)
