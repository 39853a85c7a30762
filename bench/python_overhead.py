"""The cost of the Python package against the C++ programs, measured side by side in one run (machines here are
noisy: each pair is interleaved and repeated, and the ratios are of medians).

    python bench/python_overhead.py [--aancf-run build/examples/aancf-run] [--repeats 5]

1. The falling-cable benchmark (examples/scenarios/falling_cable.toml, 3 s at the paper's dt, on its 6 elements and
   on the paper's uniform 36) through Scenario.run against aancf-run: the integration time of each (result.json's
   wall_time_integration_s: the same run loop, so the ratio measures the binding, the GIL release and the
   interpreter beside the run), and the whole call (aancf-run as a process: its start and exit included).
2. A Python loop of Simulation.step() over the same 3 s on 36 elements against one Simulation.run_to(3): the cost
   of a call from Python per step. (Leaves out: the files, which a stepped simulation does not write.)
3. A sweep of 8 equal cases (the falling cable's 3 s on 72 elements, about 0.25 s each) on a LocalCluster of 2
   workers against the 8 run one after the other in this process: the rate ratio (the cluster's start-up is timed
   apart and left out; cases of a few ms are bound by the overhead of 4., not by the workers).
4. The sweep's overhead per case: 16 cases of a static cantilever of ~1 ms on one worker; (sweep wall time) / 16
   less the mean run time inside the task (case.json's wall_time_s).
Targets (issue): 1. within 1.03x; 2. within 1.10x; 3. at least 1.8x; 4. under 50 ms.
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import aancf

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "examples" / "scenarios" / "falling_cable.toml"


def program_run(aancf_run, path, overrides_text, folder):
    """aancf-run of the scenario with overrides (written as a file): (integration, whole call) [s]."""
    scenario_file = Path(folder) / "case.toml"
    scenario_file.write_text(overrides_text)
    start = time.perf_counter()
    subprocess.run([aancf_run, str(scenario_file), "--out", str(Path(folder) / "program"), "--quiet",
                    "--overwrite"], check=True, capture_output=True)
    whole = time.perf_counter() - start
    result = json.loads((Path(folder) / "program" / "result.json").read_text())
    return result["wall_time_integration_s"], whole


def python_run(scenario, folder):
    start = time.perf_counter()
    result = scenario.run(out=Path(folder) / "python", overwrite=True)
    whole = time.perf_counter() - start
    return result.result["wall_time_integration_s"], whole


def bench_runs(aancf_run, repeats):
    print("1. the falling cable, 3 s at dt = 2.5e-4 s: Scenario.run against aancf-run (medians of", repeats, "pairs)")
    print(f"   {'elements':>8} {'C++ integr. [s]':>16} {'Python integr. [s]':>19} {'ratio':>7} "
          f"{'C++ call [s]':>13} {'Python call [s]':>16} {'ratio':>7}")
    for elements in (6, 36):
        scenario = aancf.Scenario.from_file(SCENARIO).with_overrides({"cable.elements": elements})
        program, python = [], []
        with tempfile.TemporaryDirectory() as folder:
            for _ in range(repeats):
                program.append(program_run(aancf_run, SCENARIO, scenario.canonical_text, folder))
                python.append(python_run(scenario, folder))
        ci, cw = (statistics.median(x[k] for x in program) for k in (0, 1))
        pi, pw = (statistics.median(x[k] for x in python) for k in (0, 1))
        print(f"   {elements:>8} {ci:>16.4f} {pi:>19.4f} {pi / ci:>7.3f} {cw:>13.4f} {pw:>16.4f} {pw / cw:>7.3f}")


def bench_steps(repeats):
    scenario = aancf.Scenario.from_file(SCENARIO).with_overrides({"cable.elements": 36})
    loop, whole = [], []
    for _ in range(repeats):
        sim = scenario.simulation()
        start = time.perf_counter()
        for _ in range(12000):
            sim.step()
        loop.append(time.perf_counter() - start)
        sim = scenario.simulation()
        start = time.perf_counter()
        sim.run_to(3.0)
        whole.append(time.perf_counter() - start)
    a, b = statistics.median(loop), statistics.median(whole)
    print(f"2. 12000 steps on 36 elements: a step() loop {a:.4f} s, one run_to {b:.4f} s: ratio {a / b:.3f} "
          f"({(a - b) / 12000 * 1e6:.2f} us per call)")


def bench_sweep(repeats):
    from dask.distributed import Client, LocalCluster

    scenario = aancf.Scenario.from_file(SCENARIO).with_overrides(
        {"cable.elements": 72, "output.snapshots": [3.0]})
    # 8 equal cases with distinct keys: output intervals that divide 3 s, which change no step
    cases = [{"analysis.output_every": every} for every in (0.01, 0.02, 0.025, 0.04, 0.05, 0.1, 0.125, 0.2)]
    start = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address=None)
    client = Client(cluster)
    startup = time.perf_counter() - start
    serial, parallel = [], []
    try:
        client.run(lambda: __import__("aancf"))  # the workers import the package before the clock starts
        for _ in range(repeats):
            start = time.perf_counter()
            for case in cases:
                scenario.with_overrides(case).run()
            serial.append(time.perf_counter() - start)
            with tempfile.TemporaryDirectory() as store:
                start = time.perf_counter()
                result = aancf.sweep(scenario, cases=cases, store=store, client=client, progress=False)
                parallel.append(time.perf_counter() - start)
                assert not result.failed
        a, b = statistics.median(serial), statistics.median(parallel)
        print(f"3. 8 cases of 3 s on 72 elements: serial {a:.3f} s, a sweep on 2 workers {b:.3f} s: rate ratio "
              f"{a / b:.2f} (the LocalCluster's start-up, {startup:.2f} s, left out)")
        client.close()
        cluster.close()
        cluster = LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=None)
        client = Client(cluster)
        client.run(lambda: __import__("aancf"))
        tiny = aancf.Scenario.from_file(ROOT / "examples" / "scenarios" / "cantilever_tip_force.toml")
        overheads = []
        for _ in range(repeats):
            with tempfile.TemporaryDirectory() as store:
                start = time.perf_counter()
                result = aancf.sweep(tiny, cases=[{"cable.elements": 4 + k} for k in range(16)], store=store,
                                     client=client, progress=False)
                wall = time.perf_counter() - start
            inside = statistics.mean(r["wall_time_s"] for r in result.records)
            overheads.append(wall / 16 - inside)
        print(f"4. the sweep's overhead per case (16 static cases on one worker): {statistics.median(overheads) * 1e3:.1f}"
              f" ms (the runs inside the tasks: {inside * 1e3:.1f} ms each)")
    finally:
        client.close()
        cluster.close()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--aancf-run", default=str(ROOT / "build" / "examples" / "aancf-run"))
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    print(f"aancf {aancf.__version__}, {os.cpu_count()} cores")
    bench_runs(args.aancf_run, args.repeats)
    bench_steps(args.repeats)
    bench_sweep(max(1, args.repeats // 2))


if __name__ == "__main__":
    main()
