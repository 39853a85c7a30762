"""Parameter sweeps on Dask: each case a scenario with overrides, run as one task, stored under a stable key.

The store (a folder; on a cluster, one that every worker sees)::

    <store>/cases/<key>/            aancf-run's files of the case, and case.json (overrides, status, wall time)
    <store>/summary.csv             one row per case, rebuilt from the case folders (summary.parquet with pyarrow)
    <store>/.staging/               attempts in progress; each is renamed into cases/ whole when it ends

A case's key is the hash of its scenario after the overrides (Scenario.key), so the same sweep run again skips the
cases it finished: after a crash, a Ctrl-C or with more values. A case whose run fails (a step that cannot be
completed, a model that is not well posed) is stored as failed with its message, not raised and not retried; a
case whose worker is killed is retried by Dask and stored once (the first attempt to finish renames its folder in,
a later one finds it there).
"""
import csv
import hashlib
import itertools
import json
import os
import shutil
import time
import uuid
from pathlib import Path

from ._errors import ScenarioError
from .result import Result
from .scenario import Scenario, override_list


def cases_of_grid(grid):
    """The cases of a grid {key: [values]}: every combination, the first key varying slowest."""
    keys = list(grid)
    return [dict(zip(keys, values)) for values in itertools.product(*(list(grid[k]) for k in keys))]


def _staging(store, key):
    """A new folder for an attempt at case `key`, beside the store's cases."""
    staging = store / ".staging" / f"{key}-{uuid.uuid4().hex[:8]}"
    staging.mkdir(parents=True, exist_ok=True)
    return staging


def _store(store, key, record, staging):
    """Writes record as case.json into the attempt's folder and renames that into cases/<key> whole (atomic);
    returns the stored record, another attempt's where that one was first."""
    (staging / "case.json").write_text(json.dumps(record, indent=1) + "\n")
    folder = store / "cases" / key
    folder.parent.mkdir(parents=True, exist_ok=True)
    try:
        os.rename(staging, folder)
    except OSError:  # another attempt stored it first
        shutil.rmtree(staging, ignore_errors=True)
        return json.loads((folder / "case.json").read_text())
    return record


def run_case(text, origin, overrides, store, key):
    """One case, run in a worker: its case.json record (also when the case was stored already)."""
    from . import _aancf

    store = Path(store)
    record_file = store / "cases" / key / "case.json"
    if record_file.exists():
        return json.loads(record_file.read_text())
    staging = _staging(store, key)
    record = {"key": key, "overrides": overrides, "status": "failed", "error": "", "exit_status": 1}
    start = time.perf_counter()
    try:  # the run reads and checks the scenario itself: a refusal raises ScenarioError before anything is written
        record["exit_status"] = _aancf.run(text, origin, override_list(overrides), str(staging), True, False)
        result = Result.load(staging)
        record["status"] = result.status
        record["error"] = result.error
    except ScenarioError as error:  # a model that is not well posed
        record["status"] = "invalid"
        record["error"] = str(error)
    except Exception as error:  # noqa: BLE001 - stored, as the sweep promises, with its message
        record["error"] = f"{type(error).__name__}: {error}"
    record["wall_time_s"] = time.perf_counter() - start
    if record["exit_status"] >= 128:  # a signal stopped the run (the cluster shutting down): not stored, so that
        shutil.rmtree(staging, ignore_errors=True)  # the sweep run again runs the case
        return record
    return _store(store, key, record, staging)


def _scalars(result_json):
    """The scalar results of result.json, flat: tip_x.., final_elements, counters, frequencies_k, load_factor."""
    row = {}
    for name, value in (result_json.get("tip") and zip("xyz", result_json["tip"])) or []:
        row[f"tip_{name}"] = value
    for name in ("final_time", "final_elements", "load_factor", "contact_length", "touchdown_s", "wall_time_s",
                 "wall_time_integration_s"):
        if isinstance(result_json.get(name), (int, float)):
            row[name] = result_json[name]
    for name, value in (result_json.get("counters") or {}).items():
        if isinstance(value, (int, float)):
            row[name] = value
    for k, omega in enumerate(result_json.get("frequencies") or [], start=1):
        row[f"omega_{k}"] = omega
    for k, reaction in enumerate(result_json.get("reactions") or [], start=1):
        if isinstance(reaction, dict):
            for name in ("fx", "fy", "fz"):
                if isinstance(reaction.get(name), (int, float)):
                    row[f"reaction_{k}_{name}"] = reaction[name]
    return row


def rebuild_summary(store):
    """summary.csv (and summary.parquet where pyarrow is installed) of every case folder; returns the rows."""
    store = Path(store)
    rows = []
    for record_file in sorted((store / "cases").glob("*/case.json")):
        record = json.loads(record_file.read_text())
        row = {"key": record["key"]}
        row.update({f"override.{k}": v for k, v in record["overrides"].items()})
        row.update({"status": record["status"], "wall_time": record.get("wall_time_s"), "error": record["error"]})
        result_file = record_file.parent / "result.json"
        if result_file.exists():
            row.update(_scalars(json.loads(result_file.read_text())))
        rows.append(row)
    columns = []
    for row in rows:
        columns += [c for c in row if c not in columns]
    temporary = store / ".summary.csv.tmp"
    with open(temporary, "w", newline="") as out:
        writer = csv.DictWriter(out, fieldnames=columns)
        writer.writeheader()
        writer.writerows(rows)
    os.replace(temporary, store / "summary.csv")
    try:
        import pandas as pd
        import pyarrow  # noqa: F401

        frame = pd.DataFrame(rows, columns=columns)
        frame.to_parquet(store / ".summary.parquet.tmp")
        os.replace(store / ".summary.parquet.tmp", store / "summary.parquet")
    except ImportError:
        pass
    return rows


class SweepResult:
    """The store of a sweep after it ran: ``summary`` (the rows of summary.csv, dicts), ``records`` (the case.json
    of each case of this sweep, in its order) and ``result(k)``, the k-th case's :class:`aancf.Result`."""

    def __init__(self, store, records, summary):
        self.store = str(store)
        self.records = records
        self.summary = summary

    def result(self, k):
        return Result.load(Path(self.store) / "cases" / self.records[k]["key"])

    @property
    def failed(self):
        return [r for r in self.records if r["status"] != "completed"]

    def to_pandas(self):
        import pandas as pd

        return pd.DataFrame(self.summary)

    def __repr__(self):
        return f"SweepResult({self.store}: {len(self.records)} cases, {len(self.failed)} not completed)"


def _client_of(client):
    """(client, owned): a Dask client for None (a LocalCluster: one worker process per core, one thread each,
    on loopback), a scheduler address, or the Client given."""
    from dask.distributed import Client, LocalCluster

    if client is None:
        cluster = LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=None)
        return Client(cluster), True
    if isinstance(client, str):
        return Client(client), True
    return client, False


def sweep(scenario, grid=None, cases=None, store="sweeps/sweep", client=None, progress=True):
    """Runs each case of ``grid`` ({key: [values]}, every combination) or ``cases`` ([{key: value}, ...]) of the
    scenario, one Dask task each, into ``store``; returns a :class:`SweepResult`. Finished cases are skipped.

    ``client``: None starts a LocalCluster on this machine; ``"tcp://host:8786"`` or a ``dask.distributed.Client``
    (e.g. of dask-jobqueue's SLURMCluster) runs the same sweep on a cluster, whose workers must see ``store``.
    """
    if (grid is None) == (cases is None):
        raise ValueError("sweep: give grid={...} or cases=[...], not both or neither")
    if isinstance(scenario, (str, os.PathLike)):
        scenario = Scenario.from_file(scenario)
    case_list = cases_of_grid(grid) if grid is not None else [dict(c) for c in cases]
    store = Path(store)
    (store / "cases").mkdir(parents=True, exist_ok=True)
    records = [None] * len(case_list)
    pending = []  # (index, key, overrides)
    for k, overrides in enumerate(case_list):
        try:
            key = scenario.with_overrides(overrides).key
        except ScenarioError as error:  # a bad override: the case is stored as invalid (its key: of its text)
            text = json.dumps(overrides, sort_keys=True, default=str)
            key = "invalid-" + hashlib.sha256(text.encode("utf-8")).hexdigest()[:20]
            records[k] = _store_invalid(store, key, overrides, str(error))
            continue
        done = store / "cases" / key / "case.json"
        if done.exists():
            records[k] = json.loads(done.read_text())
        else:
            pending.append((k, key, overrides))
    merged = [dict(scenario.overrides, **o) for o in case_list]
    if pending:
        records_of = _run_pending(scenario, pending, merged, store, client, progress, len(case_list))
        for k, record in records_of.items():
            records[k] = record
    shutil.rmtree(store / ".staging", ignore_errors=True)  # attempts of killed workers
    return SweepResult(store, records, rebuild_summary(store))


def _store_invalid(store, key, overrides, message):
    """A case whose overrides the reader refused, stored as invalid (once)."""
    record_file = store / "cases" / key / "case.json"
    if record_file.exists():
        return json.loads(record_file.read_text())
    record = {"key": key, "overrides": overrides, "status": "invalid", "error": message, "exit_status": 2,
              "wall_time_s": 0.0}
    return _store(store, key, record, _staging(store, key))


def _run_pending(scenario, pending, merged, store, client, progress, total):
    from dask.distributed import as_completed

    client, owned = _client_of(client)
    bar = None
    try:
        futures = {}
        for k, key, _ in pending:
            future = client.submit(run_case, scenario.text, scenario.origin, merged[k], str(store.resolve()), key,
                                   key=f"aancf-case-{key}", pure=False, retries=0)
            futures[future] = k
        if progress:
            from tqdm.auto import tqdm

            bar = tqdm(total=total, initial=total - len(pending), desc="aancf sweep", unit="case")
        records, failed = {}, 0
        for future in as_completed(futures):
            k = futures[future]
            records[k] = future.result()
            failed += records[k]["status"] != "completed"
            if bar is not None:
                running = len(futures) - len(records)
                bar.set_postfix(done=len(records), failed=failed, running=running, refresh=False)
                bar.update(1)
        return records
    finally:
        if bar is not None:
            bar.close()
        if owned:
            cluster = getattr(client, "cluster", None)
            client.close()
            if cluster is not None:
                cluster.close()
