"""The result of a run: aancf-run's files, with its CSV tables as numpy arrays named by their headers."""
import io
import json
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np


class Table:
    """One CSV file of a run as columns, float64 in SI units.

    ``table["tip_x"]`` is a view (not a copy) of that column of ``table.array`` (rows x columns, C order); an empty
    cell is NaN. A column of words (events.csv's ``action``) is in ``table.text[name]`` (and NaN in the array).
    """

    def __init__(self, columns, array, text=None):
        self.columns = list(columns)
        self.array = array
        self.text = dict(text or {})
        self._index = {name: k for k, name in enumerate(self.columns)}

    @classmethod
    def parse(cls, data):
        lines = data.decode("utf-8").splitlines()
        if not lines:
            return cls([], np.zeros((0, 0)))
        columns = lines[0].split(",")
        body = [line for line in lines[1:] if line]
        try:
            array = np.loadtxt(io.StringIO("\n".join(body)), delimiter=",", ndmin=2, dtype=np.float64)
            if array.size == 0:
                array = np.zeros((0, len(columns)))
            return cls(columns, np.ascontiguousarray(array))
        except ValueError:
            pass  # empty cells or words: cell by cell
        array = np.full((len(body), len(columns)), np.nan)
        words = {}
        for i, line in enumerate(body):
            for k, cell in enumerate(line.split(",")[: len(columns)]):
                if cell == "":
                    continue
                try:
                    array[i, k] = float(cell)
                except ValueError:
                    words.setdefault(columns[k], [""] * len(body))[i] = cell
        return cls(columns, array, {name: np.array(values) for name, values in words.items()})

    def __getitem__(self, name):
        if name in self.text:
            return self.text[name]
        try:
            return self.array[:, self._index[name]]
        except KeyError:
            raise KeyError(f"no column {name!r}; the columns are {', '.join(self.columns)}") from None

    def __contains__(self, name):
        return name in self._index

    def __len__(self):
        return self.array.shape[0]

    def keys(self):
        return list(self.columns)

    def __repr__(self):
        return f"Table({len(self)} rows: {', '.join(self.columns)})"

    def to_pandas(self):
        """A pandas DataFrame of the table (pandas must be installed)."""
        import pandas as pd

        frame = pd.DataFrame(self.array, columns=self.columns)
        for name, values in self.text.items():
            frame[name] = values
        return frame


class Result:
    """What a run wrote: ``files`` (name -> bytes, every file of the folder), the reports ``result`` (result.json)
    and ``report`` (run.json), and each CSV file as a :class:`Table` (``history``, ``snapshots``, ``envelope``,
    ``configuration``, ``modes``, ``events``, ``reactions``, ``sensors``, ``probes``, ``curvature``, ``shape``;
    None where the run wrote no such file; ``table(name)`` for any other)."""

    _tables = ("history", "snapshots", "envelope", "configuration", "modes", "events", "reactions", "sensors",
               "probes", "curvature", "shape")

    def __init__(self, files, folder=None, exit_status=0):
        self.files = dict(files)
        self.folder = folder
        self.exit_status = exit_status
        self._parsed = {}
        self.result = json.loads(self.files["result.json"]) if "result.json" in self.files else {}
        self.report = json.loads(self.files["run.json"]) if "run.json" in self.files else {}

    @classmethod
    def load(cls, folder, exit_status=0, in_memory=False):
        """The result in the folder a run wrote (``in_memory``: it is about to be removed; the result keeps no
        reference to it)."""
        root = Path(folder)
        files = {}
        if root.is_dir():
            for path in sorted(root.rglob("*")):
                if path.is_file() and not path.name.startswith("."):
                    files[path.relative_to(root).as_posix()] = path.read_bytes()
        return cls(files, None if in_memory else str(root), exit_status)

    @property
    def status(self):
        """"completed", "failed", "interrupted" or "unhealthy" (result.json's)."""
        return self.result.get("status", self.report.get("status", "failed"))

    @property
    def error(self):
        return self.result.get("error", self.report.get("error", ""))

    @property
    def ok(self):
        return self.status == "completed"

    def table(self, name):
        """The CSV file name (with or without .csv) as a Table, or None."""
        file = name if name.endswith(".csv") else name + ".csv"
        if file not in self._parsed:
            self._parsed[file] = Table.parse(self.files[file]) if file in self.files else None
        return self._parsed[file]

    def __getattr__(self, name):
        if name in Result._tables:
            return self.table(name)
        raise AttributeError(name)

    def to_pandas(self, name="history"):
        return self.table(name).to_pandas()

    def save(self, folder, overwrite=False):
        """Writes the run's files into ``folder`` byte for byte as aancf-run wrote them; the folder appears whole
        (written beside it, then renamed). Refuses a folder that holds another run unless ``overwrite``."""
        target = Path(folder)
        if target.exists():
            if not overwrite and any(target.iterdir()):
                raise FileExistsError(f"{target} is not empty (pass overwrite=True to replace it)")
        target.parent.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=".aancf-save-", dir=target.parent))
        for name, data in self.files.items():
            path = staging / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(data)
        if target.exists():
            shutil.rmtree(target)
        os.replace(staging, target)
        return str(target)

    def __repr__(self):
        tables = [name for name in Result._tables if name + ".csv" in self.files]
        return f"Result({self.status}, tables: {', '.join(tables)})"
