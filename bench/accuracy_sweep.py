"""The falling cable's accuracy per cost (docs/RESULTS.md, "One tolerance in space and time") as a sweep of the
Python package on Dask: fixed pairs (uniform elements x fixed dt) and the recommended preset over its tolerance,
against uniform 144 at dt = 1.25e-4 s, each case one task of aancf.sweep (resumable: a second call with the same
--store only reads).

    python bench/accuracy_sweep.py [--store sweeps/accuracy] [--scheduler tcp://host:8786]

The error is the largest distance of the tip from the reference's over history.csv's output times (every 0.01 s of
the 3 s), as bench/time_accuracy measures it; the cost is result.json's integration wall time (the run loop's
steps; reading the scenario, the static start and the files' writing left out). Wall times come from the sweep's
workers running side by side (two on two cores): they compare with each other, not with bench/time_accuracy's.
"""
import argparse
from pathlib import Path

import numpy as np

import aancf

ROOT = Path(__file__).resolve().parents[1]


def cases():
    fixed = [{"cable.elements": n, "analysis.dt": dt} for n in (12, 18, 24, 36, 48)
             for dt in (2.5e-4, 5e-4, 1e-3, 2e-3)]
    preset = [{"adaptivity.preset": "recommended", "adaptivity.tolerance": tol} for tol in (1e-2, 3e-3, 1e-3, 3e-4,
                                                                                         1e-4)]
    reference = [{"cable.elements": 144, "analysis.dt": 1.25e-4}]
    return reference + fixed + preset


def tip_path(result):
    h = result.history
    return np.column_stack([h["tip_x"], h["tip_y"]])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--store", default="sweeps/accuracy")
    parser.add_argument("--scheduler", default=None)
    args = parser.parse_args()
    scenario = aancf.Scenario.from_file(ROOT / "examples" / "scenarios" / "falling_cable.toml")
    all_cases = cases()
    sweep = aancf.sweep(scenario, cases=all_cases, store=args.store, client=args.scheduler)
    if sweep.failed:
        raise SystemExit(f"accuracy_sweep: {len(sweep.failed)} cases did not complete: {sweep.failed[0]['error']}")
    reference = tip_path(sweep.result(0))
    print(f"{'run':<34} {'error [m]':>10} {'integration [s]':>16} {'steps':>7} {'mean elements':>14}")
    for k, case in enumerate(all_cases[1:], start=1):
        result = sweep.result(k)
        error = float(np.max(np.linalg.norm(tip_path(result) - reference, axis=1)))
        history = result.history
        elements = float(np.mean(history["elements"]))
        if "adaptivity.preset" in case:
            name = f"preset, TOL {case['adaptivity.tolerance']:g}"
        else:
            name = f"uniform {case['cable.elements']}, dt {case['analysis.dt']:g}"
        counters = result.result["counters"]
        print(f"{name:<34} {error:>10.3g} {result.result['wall_time_integration_s']:>16.4f} {counters['steps']:>7} "
              f"{elements:>14.1f}")


if __name__ == "__main__":
    main()
