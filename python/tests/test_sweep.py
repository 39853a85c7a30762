"""Sweeps on Dask: every case stored once, through a killed worker and an interrupted driver; failures stored."""
import csv
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

import aancf
from conftest import short_falling_cable

distributed = pytest.importorskip("distributed")

# 12 small cases: 0.05 s of the falling cable on 3 ... 8 elements, with two output intervals
GRID = {"cable.elements": [3, 4, 5, 6, 7, 8], "analysis.output_every": [0.01, 0.025]}


def stored(store):
    return sorted(p.parent.name for p in (Path(store) / "cases").glob("*/case.json"))


def check_store(store, count):
    keys = stored(store)
    assert len(keys) == count == len(set(keys))
    with open(Path(store) / "summary.csv") as f:
        rows = list(csv.DictReader(f))
    assert sorted(r["key"] for r in rows) == keys
    assert not (Path(store) / ".staging").exists()
    return rows


@pytest.fixture
def cluster():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                       dashboard_address=None)
    client = distributed.Client(cluster)
    yield client
    client.close()
    cluster.close()


def test_a_killed_worker_s_cases_are_retried_and_stored_once(tmp_path, cluster):
    store = tmp_path / "store"
    pids = list(cluster.run(os.getpid).values())
    killed = []

    def kill_one_worker_mid_sweep():
        deadline = time.time() + 60
        while len(stored(store)) < 3 and time.time() < deadline:
            time.sleep(0.01)
        os.kill(pids[0], signal.SIGKILL)  # a worker dies while it runs a case
        killed.append(len(stored(store)))

    killer = threading.Thread(target=kill_one_worker_mid_sweep)
    killer.start()
    scenario = short_falling_cable(**{"analysis.t_end": 0.15})
    result = aancf.sweep(scenario, grid=GRID, store=store, client=cluster, progress=False)
    killer.join()
    assert killed and killed[0] < 12, "the worker was killed after the sweep ended"
    rows = check_store(store, 12)
    assert all(r["status"] == "completed" for r in rows), [r["error"] for r in rows]
    assert [r["status"] for r in result.records] == ["completed"] * 12
    # each case has its overrides and its own results
    assert {(int(r["override.cable.elements"]), float(r["override.analysis.output_every"])) for r in rows} == {
        (e, o) for e in GRID["cable.elements"] for o in GRID["analysis.output_every"]}
    assert result.result(0).history["elements"][0] == 3


def test_an_interrupted_driver_resumes_and_skips_finished_cases(tmp_path):
    store = tmp_path / "store"
    scenario_file = tmp_path / "short.toml"
    scenario_file.write_text(short_falling_cable(**{"analysis.t_end": 0.15}).canonical_text)
    command = [sys.executable, "-m", "aancf.cli", str(scenario_file), "--store", str(store), "--no-progress",
               "--vary", "cable.elements=3,4,5,6,7,8", "--vary", "analysis.output_every=0.01,0.025"]
    driver = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.time() + 120
    while len(stored(store)) < 2 and time.time() < deadline and driver.poll() is None:
        time.sleep(0.01)
    driver.send_signal(signal.SIGINT)  # Ctrl-C in the middle of the sweep
    driver.communicate(timeout=120)
    before = {k: (store / "cases" / k / "case.json").stat().st_mtime_ns for k in stored(store)}
    assert 2 <= len(before) < 12
    rerun = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert rerun.returncode == 0, rerun.stderr
    assert "12 cases, 0 not completed" in rerun.stdout
    rows = check_store(store, 12)
    assert all(r["status"] == "completed" for r in rows)
    for key, mtime in before.items():  # the cases of the first run were not run again
        assert (store / "cases" / key / "case.json").stat().st_mtime_ns == mtime


def test_failing_cases_are_stored_as_failed_and_the_sweep_completes(tmp_path, cluster):
    scenario = short_falling_cable()
    cases = [{"cable.elements": 4},
             {"analysis.time_tolerance": 1e-14, "analysis.dt_min": 1e-4},  # a step that cannot be completed
             {"cable.elements": 0},  # a bad value: refused by the reader
             {"support[0].at": "7"}]  # a support at a node that does not exist: not well posed
    result = aancf.sweep(scenario, cases=cases, store=tmp_path / "store", client=cluster, progress=False)
    statuses = [r["status"] for r in result.records]
    assert statuses == ["completed", "failed", "invalid", "invalid"], [r["error"] for r in result.records]
    assert "cable.elements" in result.records[2]["error"]
    assert all(r["error"] for r in result.records[1:])
    check_store(tmp_path / "store", 4)
    # run again: nothing is run (the failed cases are not retried)
    again = aancf.sweep(scenario, cases=cases, store=tmp_path / "store", client=cluster, progress=False)
    assert [r["wall_time_s"] for r in again.records] == [r["wall_time_s"] for r in result.records]


def test_convergence_gives_observed_orders(tmp_path, cluster):
    # the static cantilever under a tip force: the tip deflection converges as the mesh is refined
    from conftest import SCENARIOS

    scenario = aancf.Scenario.from_file(str(SCENARIOS / "cantilever_tip_force.toml"))
    study = aancf.convergence(scenario, "cable.elements", [1, 2, 4, 8, 32], "result.tip", store=tmp_path / "c",
                              client=cluster)
    errors, orders = study["errors"], study["orders"]
    assert all(a > b for a, b in zip(errors, errors[1:])), errors
    # the cubic element's tip converges at fourth order on this elastica (docs/SCENARIOS.md); 1.5 leaves room for the
    # pre-asymptotic first meshes (1 and 2 elements of a tip bent by F L^2 / EI = 10) and fails a first-order helper
    assert all(order > 1.5 for order in orders[:2]), orders


def test_the_summary_holds_the_scalar_results(tmp_path, cluster):
    scenario = short_falling_cable()
    result = aancf.sweep(scenario, grid={"cable.elements": [4, 6]}, store=tmp_path / "s", client=cluster,
                         progress=False)
    rows = {int(r["override.cable.elements"]): r for r in result.summary}
    for elements, row in rows.items():
        case = json.loads((Path(result.store) / "cases" / row["key"] / "result.json").read_text())
        assert row["tip_x"] == case["tip"][0] and row["final_elements"] == elements
