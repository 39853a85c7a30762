#!/usr/bin/python3
"""The figure of bench/scaling: time per step and per Newton iteration per element, Newton iterations per step
and peak memory per element against the number of elements, for the refined 3 m cable and the cable of fixed
element length.

    /usr/bin/python3 scripts/plot_scaling.py out/scaling.csv

Writes scaling.png beside the CSV. Uses only the standard library and matplotlib (Debian's
python3-matplotlib), with the Agg backend.
"""

import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"refined": "tab:red", "fixed_length": "tab:blue"}
LABELS = {"refined": "3 m cable refined (L_e = 3/N m)", "fixed_length": "fixed L_e = 3/36 m (length N/12 m)"}


def main(path):
    rows = list(csv.DictReader(open(path, newline="")))
    if not rows:
        sys.exit(f"plot_scaling: {path} has no rows")
    figure, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    for cable in ("refined", "fixed_length"):
        mine = sorted((r for r in rows if r["cable"] == cable), key=lambda r: int(r["elements"]))
        if not mine:
            continue
        n = [int(r["elements"]) for r in mine]
        style = dict(color=COLORS[cable], marker="o", label=LABELS[cable])
        axes[0].plot(n, [float(r["us_per_step_per_element"]) for r in mine], **style)
        if "us_per_newton_per_element" in mine[0]:  # CSVs written before it was added lack the column
            axes[0].plot(n, [float(r["us_per_newton_per_element"]) for r in mine], color=COLORS[cable], marker="s",
                         linestyle="--", label="per Newton iteration, " + cable)
        axes[1].plot(n, [float(r["newton_per_step"]) for r in mine], **style)
        axes[1].plot(n, [float(r["factorizations_per_step"]) for r in mine], color=COLORS[cable], marker="s",
                     linestyle="--", label="factorisations, " + cable)
        axes[2].plot(n, [float(r["bytes_per_element"]) / 1024 for r in mine], **style)
        for r, x in zip(mine, n):
            if int(r["rejected_steps"]) > 0 or int(r["fallbacks"]) > 0:
                axes[0].annotate(f"{r['rejected_steps']} rejected", (x, float(r["us_per_step_per_element"])),
                                 textcoords="offset points", xytext=(4, 6), fontsize=8, color=COLORS[cable])
    axes[0].set_ylabel("time per element [us]")
    axes[1].set_ylabel("per step")
    axes[2].set_ylabel("peak resident memory per element [KiB]")
    axes[2].axhline(2.0, color="gray", linestyle=":", label="target 2 KiB")
    for axis in axes:
        axis.set_xscale("log")
        axis.set_xlabel("elements N")
        axis.grid(True, which="both", alpha=0.3)
        axis.legend(fontsize=8)
    axes[0].set_ylim(bottom=0)
    axes[1].set_ylim(bottom=0)
    axes[2].set_yscale("log")
    steps = min(int(r["steps"]) for r in rows)
    figure.suptitle(f"bench/scaling: max({steps}, 2e5/N) timed steps of 2.5e-4 s per size, each size in its own process")
    figure.tight_layout()
    target = os.path.join(os.path.dirname(os.path.abspath(path)), "scaling.png")
    figure.savefig(target, dpi=120)
    print(f"wrote {target}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
