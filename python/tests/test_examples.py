"""The example notebook and script run (the notebook's code cells in order, in one namespace, as a kernel would),
and the plots draw what they say."""
import json
import runpy
from pathlib import Path

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import aancf  # noqa: E402
import aancf.plot  # noqa: E402
from conftest import ROOT, short_falling_cable  # noqa: E402

EXAMPLES = ROOT / "python" / "examples"


def test_the_notebook_runs(monkeypatch, tmp_path):
    monkeypatch.chdir(ROOT)
    notebook = json.loads((EXAMPLES / "falling_cable.ipynb").read_text())
    namespace = {}
    for cell in notebook["cells"]:
        if cell["cell_type"] == "code":
            exec(compile("".join(cell["source"]), "falling_cable.ipynb", "exec"), namespace)
    errors, orders = namespace["study"]["errors"], namespace["study"]["orders"]
    assert all(a > b for a, b in zip(errors, errors[1:])), errors
    assert len(orders) == 2


def test_the_plots_draw_the_tables(tmp_path):
    result = short_falling_cable().run()
    ax = aancf.plot.tip_path(result)
    x, y = ax.lines[0].get_data()
    np.testing.assert_array_equal(x, result.history["tip_x"])
    np.testing.assert_array_equal(y, result.history["tip_y"])
    assert len(aancf.plot.energies(result).lines) == 5
    assert aancf.plot.elements(result).lines
    assert aancf.plot.snapshots(result).collections
    assert aancf.plot.snapshots(result, color="tension").collections
    path = aancf.plot.animate(result, tmp_path / "cable.gif")
    from PIL import Image

    with Image.open(path) as gif:
        assert gif.format == "GIF" and gif.n_frames == 2  # the snapshots at 0.02 and 0.05 s
    with pytest.raises(ValueError, match="envelope"):
        aancf.plot.envelope(result)


def test_the_example_script_runs(tmp_path, monkeypatch):
    monkeypatch.setattr("sys.argv", ["falling_cable.py", str(tmp_path)])
    runpy.run_path(str(EXAMPLES / "falling_cable.py"), run_name="example")  # not __main__: no sweep
    assert (tmp_path / "falling_cable.png").stat().st_size > 0
    assert (tmp_path / "falling_cable.gif").read_bytes()[:4] == b"GIF8"
    assert (tmp_path / "run" / "history.csv").exists()
