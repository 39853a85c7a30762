#!/usr/bin/env python3
"""The accuracy per cost with the time axis (bench/time_accuracy, docs/RESULTS.md "One tolerance in space and
time"): for each case, the error against the integration wall time, the fixed pairs (uniform elements x fixed dt)
as a cloud, one marker per element count and the steps joined from the finest to the coarsest, and the
recommended preset over its tolerance as a line.

    build/bench/time_accuracy --repeats 3 > out/time_accuracy.txt
    /usr/bin/python3 bench/plot_time_accuracy.py out/time_accuracy.txt docs/figures

reads the tables time_accuracy prints and writes <case>_time_axis.png into the folder."""
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_accuracy_per_cost import finish_error_plot  # noqa: E402  (beside this script)


def read_tables(path):
    """{case: [(run, error, wall), ...]} from the '== case: ...' headers and the table rows under them."""
    cases, case = {}, None
    for line in open(path):
        header = re.match(r"== (\w+):", line)
        if header:
            case = header.group(1)
            cases[case] = []
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if case is None or len(cells) < 3 or cells[0] in ("run", "---"):
            continue
        try:
            cases[case].append((cells[0], float(cells[1]), float(cells[2])))
        except ValueError:
            continue
    return cases


def main(text, folder):
    cases = read_tables(text)
    if not cases:
        sys.exit(f"plot_time_accuracy.py: no tables of time_accuracy in {text}")
    os.makedirs(folder, exist_ok=True)
    for case, runs in cases.items():
        fig, ax = plt.subplots(figsize=(7.5, 5.5))
        pairs = {}
        for name, error, wall in runs:
            fixed = re.match(r"uniform (\d+), dt (\S+)", name)
            if fixed:
                pairs.setdefault(int(fixed.group(1)), []).append((wall, error))
        for elements, points in sorted(pairs.items()):
            ax.loglog([w for w, _ in points], [e for _, e in points], marker="o", linestyle=":", alpha=0.7,
                      label=f"uniform {elements}, fixed dt")
        preset = [(wall, error) for name, error, wall in runs if name.startswith("recommended")]
        ax.loglog([w for w, _ in preset], [e for _, e in preset], marker="*", markersize=11, linestyle="-",
                  color="black", label="recommended preset (one TOL)")
        finish_error_plot(fig, ax, "integration wall time [s] (median)",
                          f"{case}: error against wall time, space and time",
                          os.path.join(folder, f"{case}_time_axis.png"))
    print(f"plot_time_accuracy.py: figures in {folder}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
