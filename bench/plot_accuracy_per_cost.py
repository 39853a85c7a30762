#!/usr/bin/env python3
"""The accuracy-per-cost fronts of bench/accuracy_per_cost: for each case, the error against the
time-averaged element count and against the integration wall time, one marker per family of runs.

    /usr/bin/python3 bench/plot_accuracy_per_cost.py out/accuracy_per_cost

reads accuracy_per_cost.csv there and writes <case>_elements.png and <case>_time.png beside it."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {  # family: (marker, linestyle) -- lines join the runs of a family in the order they were made
    "uniform": ("o", "-"),
    "graded": ("s", ""),
    "paper": ("^", ""),
    "recommended": ("*", "-"),
}


def finish_error_plot(fig, ax, xlabel, title, path):
    """Labels, grid and legend of an error-against-cost plot (log-log), saved to path and closed."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel("error: largest probe distance to the reference [m]")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(folder):
    rows = list(csv.DictReader(open(os.path.join(folder, "accuracy_per_cost.csv"))))
    for case in dict.fromkeys(r["case"] for r in rows):
        case_rows = [r for r in rows if r["case"] == case]
        for axis, column, label in (("elements", "average_elements", "time-averaged elements"),
                                    ("time", "wall_median", "integration wall time [s] (median)")):
            fig, ax = plt.subplots(figsize=(7.5, 5.5))
            for family in dict.fromkeys(r["family"] for r in case_rows):
                runs = [r for r in case_rows if r["family"] == family]
                marker, line = STYLE.get(family, ("x", ":"))
                x = [float(r[column]) for r in runs]
                y = [float(r["error"]) for r in runs]
                ax.loglog(x, y, marker=marker, linestyle=line, label=family,
                          markersize=10 if family == "recommended" else 6)
            finish_error_plot(fig, ax, label, f"{case}: accuracy per cost", os.path.join(folder, f"{case}_{axis}.png"))
    print(f"plot_accuracy_per_cost.py: figures in {folder}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/accuracy_per_cost")
