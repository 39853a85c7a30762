"""The scenario layer: the Python run of every shipped scenario writes aancf-run's files, errors name the key,
overrides are checked as the file's values are, and results are numpy views."""
import json
import re
import shutil
import subprocess

import numpy as np
import pytest

import aancf
from conftest import SCENARIOS, short_falling_cable

TIME_KEYS = re.compile(r"^(wall_time|microseconds_per|elapsed|started|finished|host|date)")


def without_times(value):
    """A report less the members whose values are wall times or host facts (as scripts/compare-outputs.sh)."""
    if isinstance(value, dict):
        return {k: without_times(v) for k, v in value.items() if not TIME_KEYS.match(k)}
    if isinstance(value, list):
        return [without_times(v) for v in value]
    return value


def files_of(folder):
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.mark.parametrize("path", sorted(SCENARIOS.glob("*.toml")), ids=lambda p: p.stem)
def test_each_shipped_scenario_writes_aancf_runs_files(path, aancf_run, tmp_path):
    # Both runs write into the same folder name (run.json names it), each then moved aside; every file but the
    # two reports must be equal byte for byte, the reports less their wall times.
    run = tmp_path / "run"
    subprocess.run([aancf_run, str(path), "--out", str(run), "--quiet"], check=True, capture_output=True)
    shutil.move(str(run), str(tmp_path / "program"))
    result = aancf.Scenario.from_file(str(path)).run(out=run)
    assert result.ok, result.error
    program, python = files_of(tmp_path / "program"), files_of(run)
    assert sorted(program) == sorted(python)
    for name in program:
        if name.endswith(".json"):
            assert without_times(json.loads(program[name])) == without_times(json.loads(python[name])), name
        else:
            assert program[name] == python[name], name


def test_a_run_in_memory_saves_the_files_it_wrote(tmp_path):
    scenario = short_falling_cable()
    kept = scenario.run(out=tmp_path / "kept")
    in_memory = scenario.run()
    assert in_memory.folder is None
    in_memory.save(tmp_path / "saved")
    saved = files_of(tmp_path / "saved")
    assert sorted(saved) == sorted(files_of(tmp_path / "kept"))
    assert saved["history.csv"] == kept.files["history.csv"]
    with pytest.raises(FileExistsError):
        in_memory.save(tmp_path / "saved")


def test_tables_are_views_named_by_the_csv_headers():
    result = short_falling_cable().run()
    history = result.history
    assert history.columns == result.files["history.csv"].decode().splitlines()[0].split(",")
    assert history.array.dtype == np.float64 and history.array.flags["C_CONTIGUOUS"]
    tip_y = history["tip_y"]
    assert np.shares_memory(tip_y, history.array)  # a view, as documented: no copy
    history.array[-1, history.columns.index("tip_y")] = 42.0
    assert tip_y[-1] == 42.0
    # 0.05 s every 0.01 s: six rows, at the printed times
    np.testing.assert_array_equal(history["t"], [0, 0.01, 0.02, 0.03, 0.04, 0.05])
    assert result.snapshots is not None and set(np.unique(result.snapshots["t"])) == {0.02, 0.05}
    with pytest.raises(KeyError, match="tip_y"):
        history["no_such_column"]


def test_errors_name_the_key_and_line(falling_cable_text):
    bad = falling_cable_text.replace("elements = 6", "elements = -6")
    with pytest.raises(aancf.ScenarioError) as error:
        aancf.Scenario.from_text(bad, "bad.toml")
    assert error.value.key == "cable.elements"
    line = bad.splitlines().index("elements = -6") + 1
    assert error.value.line == line and str(error.value).startswith(f"bad.toml:{line}: cable.elements")
    with pytest.raises(aancf.ScenarioError) as error:
        aancf.Scenario.from_text("[cable\nlength = 1", "syntax.toml")
    assert error.value.key == "(syntax)" and error.value.line == 1
    with pytest.raises(aancf.ScenarioError) as error:
        aancf.Scenario.from_text(falling_cable_text, "f.toml").with_overrides({"analysis.dt": -1e-3})
    assert error.value.key == "analysis.dt" and "must be" in str(error.value)
    with pytest.raises(aancf.ScenarioError) as error:  # an unknown key is refused, overridden or not
        aancf.Scenario.from_text(falling_cable_text, "f.toml").with_overrides({"cable.lenght": 2.0})
    assert "lenght" in error.value.key
    with pytest.raises(aancf.ScenarioError) as error:
        aancf.Scenario.from_text(falling_cable_text, "f.toml").with_overrides({"support[3].at": "end"})
    assert error.value.key == "support[3].at" and "no element 3" in str(error.value)
    with pytest.raises(aancf.ScenarioError, match="is a directory"):
        aancf.Scenario.from_file(SCENARIOS)


def test_overrides_are_the_files_values_and_keys_are_stable(falling_cable_text):
    base = aancf.Scenario.from_text(falling_cable_text, "f.toml")
    same = base.with_overrides({"cable.elements": 6, "analysis.dt": 2.5e-4})  # the file's own values
    assert same.key == base.key and same.canonical_text == base.canonical_text
    rewritten = falling_cable_text.replace("dt = 2.5e-4", "dt = 0.00025").replace("# m\n", "\n")
    assert aancf.Scenario.from_text(rewritten, "other.toml").key == base.key
    finer = base.with_overrides({"cable.elements": 12})
    assert finer.key != base.key and "elements = 12" in finer.canonical_text
    # overrides compose, the later winning; a run with one has its value
    result = short_falling_cable(**{"cable.elements": 4}).with_overrides({"cable.elements": 5}).run()
    assert result.history["elements"][0] == 5


def test_a_failed_run_returns_its_status():
    # an error-controlled step that the smallest allowed step cannot satisfy: status failed, the message says why
    result = short_falling_cable(**{"analysis.time_tolerance": 1e-14, "analysis.dt_min": 1e-4}).run()
    assert result.status == "failed" and not result.ok
    assert "dt_min" in result.error or "smallest" in result.error
