"""The paper's falling cable from Python: a run, its figures, a stepped simulation and a sweep over meshes.

    python python/examples/falling_cable.py [OUT_DIR]
"""
import sys
from pathlib import Path

import aancf
import aancf.plot

root = Path(__file__).resolve().parents[2]
out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/python_example")
scenario = aancf.Scenario.from_file(root / "examples" / "scenarios" / "falling_cable.toml")

# one run, as aancf-run's, its tables as numpy arrays (units SI)
result = scenario.with_overrides({"analysis.t_end": 1.0, "output.snapshots": [0.25, 0.5, 0.75, 1.0]}).run()
print(result, "tip at t = 1 s:", result.history["tip_x"][-1], result.history["tip_y"][-1], "m")
result.save(out / "run", overwrite=True)

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

figure, axes = plt.subplots(1, 3, figsize=(13, 4))
aancf.plot.tip_path(result, axes[0])
aancf.plot.energies(result, axes[1])
aancf.plot.snapshots(result, axes[2])
figure.tight_layout()
figure.savefig(out / "falling_cable.png", dpi=100)
aancf.plot.animate(result, out / "falling_cable.gif")

# the same analysis stepped from Python: an observer at the output times
simulation = scenario.with_overrides({"analysis.t_end": 0.1, "output.snapshots": [0.1]}).simulation()
simulation.run_to(0.1, observer=lambda sim: None)
print("stepped to", simulation.t, "s: tip", simulation.tip, "m,", simulation.counters["steps"], "steps")

# a sweep over the mesh on this machine's cores (a LocalCluster), stored and resumable
if __name__ == "__main__":
    sweep = aancf.sweep(scenario.with_overrides({"analysis.t_end": 0.5, "output.snapshots": [0.5]}),
                        grid={"cable.elements": [6, 12, 24]},
                        store=out / "sweep")
    for row in sweep.summary:
        print(row["override.cable.elements"], "elements: tip", row["tip_x"], row["tip_y"], "m")
