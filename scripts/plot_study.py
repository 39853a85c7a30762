#!/usr/bin/python3
"""Figures and a text summary of the falling-cable study (the paper's Figs. 7-15, THEORY.md section 5).

    /usr/bin/python3 scripts/plot_study.py OUT_DIR

OUT_DIR holds one sub-folder per run of examples/falling_cable (any names); every sub-folder with a
history.csv and a run.json is read (events.csv, snapshots.csv, shape.csv and curvature.csv are optional). Writes
into OUT_DIR/figures/:

    fig07_configurations.png           configurations at the snapshot times, element nodes marked
                                       (one panel per adaptive run; without one, the finest uniform run)
    fig08_element_count.png            element count over time of the adaptive runs, time average in the legend
    fig09_uniform_convergence.png      tip displacement x, y of all uniform runs
    fig10_tip_displacement.png         tip displacement x, y: coarse uniform, reference, adaptive
    fig11_tip_velocity.png             tip velocity x, y: the same runs
    fig12_configurations_compared.png  configurations at 0.5, 1.0, 1.5 s of the same runs
    fig13_energy.png                   system energy of all runs, merge times marked
    fig14_curvature_1p5s.png           curvature along the cable at 1.5 s
    fig15_continuity.png               plain vs continuity-optimised merge: energy, count, tip x, tip y
    summary.txt                        the text summary, also printed to stdout

The reference is the finest uniform run (of the adaptive runs' support condition, if there are any);
the coarse uniform run is the one with 6 elements (the paper's), else the coarsest other uniform run.
A figure whose inputs are missing is skipped with a message. Uses only the standard library, numpy and
matplotlib (Debian's python3-matplotlib), with the Agg backend.
"""

import csv
import json
import math
import os
import sys
import traceback

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HISTORY_COLUMNS = ["t", "elements", "tip_x", "tip_y", "tip_vx", "tip_vy",
                   "kinetic", "strain", "gravity", "dissipated", "total"]
EVENT_NUMBER_COLUMNS = ["t", "element", "x0", "x1", "length", "dq_d0", "dq_d1",
                        "energy_before", "energy_after"]
COMPARED_TIMES = (0.5, 1.0, 1.5)      # Fig. 12
CURVATURE_TIME = 1.5                  # Fig. 14
TIME_TOLERANCE = 1e-6                 # [s], to match snapshot times written with 12 digits
ENERGY_LABEL = "system energy $E_k + E_s + E_g$\n(= total $-$ dissipated) [J]"
UNIFORM_COLORS = ["tab:blue", "tab:orange", "tab:purple", "tab:cyan", "tab:olive",
                  "tab:pink", "tab:brown", "tab:gray"]
ADAPTIVE_COLORS = {"plain": "tab:red", "continuity": "tab:green"}
OTHER_ADAPTIVE_COLORS = ["tab:brown", "tab:pink", "tab:olive"]
SNAPSHOT_CMAP = "viridis"


# --- Reading ------------------------------------------------------------------------------------

def to_float(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def read_csv(path):
    """Header and rows (lists of strings) of a CSV file; ([], []) if it is missing or empty.
    Rows of the wrong length (e.g. the last line of a run that was cut short) are dropped."""
    if not os.path.isfile(path):
        return [], []
    with open(path, newline="") as f:
        lines = list(csv.reader(f))
    if not lines:
        return [], []
    header = [h.strip() for h in lines[0]]
    rows = [row for row in lines[1:] if len(row) == len(header)]
    return header, rows


def numeric_table(path, columns):
    """{column: float array} of the named columns (NaN where a value does not parse), or None if the
    file is missing or lacks one of the columns. Rows whose first column is not a number are dropped."""
    header, rows = read_csv(path)
    if not header or any(c not in header for c in columns):
        return None
    index = [header.index(c) for c in columns]
    data = [[to_float(row[i]) for i in index] for row in rows]
    data = [values for values in data if math.isfinite(values[0])]
    array = np.array(data, dtype=float).reshape(len(data), len(columns))
    return {c: array[:, k] for k, c in enumerate(columns)}


def read_events(path):
    """The rows of events.csv as dicts (numbers as floats, "action" as a string); [] if none."""
    header, rows = read_csv(path)
    if not header or "action" not in header or "t" not in header:
        return []
    events = []
    for row in rows:
        entry = dict(zip(header, (cell.strip() for cell in row)))
        for c in EVENT_NUMBER_COLUMNS:
            if c in entry:
                entry[c] = to_float(entry[c])
        if math.isfinite(entry["t"]):
            events.append(entry)
    return events


def group_by_time(table):
    """[(t, {column: array})] of a table with a column t, in order of t."""
    if table is None or table["t"].size == 0:
        return []
    groups = []
    t = table["t"]
    order = np.argsort(t, kind="stable")
    sorted_t = t[order]
    start = 0
    for k in range(1, sorted_t.size + 1):
        if k == sorted_t.size or sorted_t[k] - sorted_t[start] > TIME_TOLERANCE:
            rows = order[start:k]
            groups.append((float(sorted_t[start]), {c: v[rows] for c, v in table.items()}))
            start = k
    return groups


class Run:
    """One output folder of falling_cable."""

    def __init__(self, folder):
        self.folder = folder
        self.name = os.path.basename(os.path.normpath(folder))
        with open(os.path.join(folder, "run.json")) as f:
            self.report = json.load(f)
        p = self.report.get("parameters", {})
        self.parameters = p

        def parameter(key, default=None):
            return p.get(key, self.report.get(key, default))

        self.mesh = str(parameter("mesh", "uniform"))
        self.adaptive = self.mesh == "adaptive"
        self.merge = str(parameter("merge", "plain")) if self.adaptive else None
        self.initial_elements = parameter("elements")
        self.support = str(parameter("support", "clamped"))
        self.status = str(self.report.get("status", "unknown"))
        self.wall_time = self.report.get("wall_time_integration_s")
        self.steps = self.report.get("counters", {}).get("steps")

        h = numeric_table(os.path.join(folder, "history.csv"), HISTORY_COLUMNS)
        if h is None or h["t"].size == 0:
            raise ValueError("history.csv has no rows with the documented columns")
        # Sorted by time with repeated times dropped, so that interpolation is well defined.
        order = np.argsort(h["t"], kind="stable")
        h = {c: v[order] for c, v in h.items()}
        keep = np.concatenate(([True], np.diff(h["t"]) > 0))
        self.history = {c: v[keep] for c, v in h.items()}
        self.events = read_events(os.path.join(folder, "events.csv"))
        self.merges = [e for e in self.events if e.get("action") == "merge"]
        self.divisions = [e for e in self.events if e.get("action") == "divide"]
        self.snapshots = group_by_time(numeric_table(os.path.join(folder, "snapshots.csv"),
                                                     ["t", "node", "s", "x", "y"]))
        self.curvature = group_by_time(numeric_table(os.path.join(folder, "curvature.csv"),
                                                     ["t", "s", "curvature"]))
        self.shape = group_by_time(numeric_table(os.path.join(folder, "shape.csv"), ["t", "s", "x", "y"]))
        if self.adaptive:
            self.label = {"plain": "AANCF (plain merge)",
                          "continuity": "AANCF (continuity-optimised)"}.get(
                              self.merge, "AANCF (%s merge)" % self.merge)
        elif self.initial_elements is not None:
            self.label = "uniform %d" % int(self.initial_elements)
        else:
            self.label = "uniform (%s)" % self.name
        self.color = "k"
        self.linestyle = "-"

    # Derived quantities.
    @property
    def t(self):
        return self.history["t"]

    def system_energy(self):
        h = self.history
        return h["kinetic"] + h["strain"] + h["gravity"]

    def tip_displacement(self, axis):
        """Tip displacement from the initial position along axis ('x' or 'y') [m]."""
        r = self.history["tip_" + axis]
        return r - r[0]

    def element_count_average(self):
        """Trapezoidal time average of the element count over the run."""
        t, n = self.t, self.history["elements"]
        duration = t[-1] - t[0]
        if duration <= 0:
            return float(n[0])
        trapezoid = getattr(np, "trapezoid", None) or np.trapz  # numpy >= 2 renamed trapz
        return float(trapezoid(n, t) / duration)

    def snapshot_at(self, time):
        for ts, group in self.snapshots:
            if abs(ts - time) <= TIME_TOLERANCE:
                return group
        return None

    def shape_at(self, time):
        for ts, group in self.shape:
            if abs(ts - time) <= TIME_TOLERANCE:
                return group
        return None

    def curvature_at(self, time):
        for ts, group in self.curvature:
            if abs(ts - time) <= TIME_TOLERANCE:
                return group
        return None

    def sort_key(self):
        if not self.adaptive:
            return (0, self.initial_elements or 0, self.name)
        return (1, {"plain": 0, "continuity": 1}.get(self.merge, 2), self.name)


def load_runs(out_dir):
    runs = []
    for name in sorted(os.listdir(out_dir)):
        folder = os.path.join(out_dir, name)
        if name == "figures" or not os.path.isdir(folder):
            continue
        if not (os.path.isfile(os.path.join(folder, "history.csv"))
                and os.path.isfile(os.path.join(folder, "run.json"))):
            continue
        try:
            runs.append(Run(folder))
        except (OSError, ValueError) as error:  # json.JSONDecodeError is a ValueError
            print("plot_study: skipping %s: %s" % (folder, error))
    runs.sort(key=Run.sort_key)
    # Labels must tell runs apart: add the support when it differs between runs, then the folder name.
    if len({r.support for r in runs}) > 1:
        for r in runs:
            r.label += " (%s)" % r.support
    labels = [r.label for r in runs]
    for r in runs:
        if labels.count(r.label) > 1:
            r.label += " [%s]" % r.name
    for r in runs:
        if r.status != "completed":
            r.label += " (%s at t = %.3g s)" % (r.status, r.t[-1])
    return runs


class Study:
    """The runs and the roles the figures give them."""

    def __init__(self, runs):
        self.runs = runs
        self.uniform = [r for r in runs if not r.adaptive]
        self.adaptive = [r for r in runs if r.adaptive]
        self.plain = next((r for r in self.adaptive if r.merge == "plain"), None)
        self.continuity = next((r for r in self.adaptive if r.merge == "continuity"), None)
        self.reference = self._reference()
        self.coarse = self._coarse()
        k = 0
        for r in self.uniform:
            if r is self.reference:
                r.color, r.linestyle = "k", "--"
                r.label += " (reference)"
            else:
                r.color = UNIFORM_COLORS[k % len(UNIFORM_COLORS)]
                k += 1
        k = 0
        for r in self.adaptive:
            if r.merge in ADAPTIVE_COLORS and r is (self.plain if r.merge == "plain" else self.continuity):
                r.color = ADAPTIVE_COLORS[r.merge]
            else:
                r.color = OTHER_ADAPTIVE_COLORS[k % len(OTHER_ADAPTIVE_COLORS)]
                k += 1

    def _reference(self):
        """The finest uniform run, of the adaptive runs' support if there are any, completed runs first."""
        if not self.uniform:
            return None
        support = self.adaptive[0].support if self.adaptive else None
        candidates = [r for r in self.uniform if r.support == support] or self.uniform
        return max(candidates, key=lambda r: (r.status == "completed", r.initial_elements or 0, r.t[-1]))

    def _coarse(self):
        """The uniform run with 6 elements (the paper's), else the coarsest other uniform run."""
        others = [r for r in self.uniform if r is not self.reference
                  and (self.reference is None or r.support == self.reference.support)]
        if not others:
            return None
        six = [r for r in others if r.initial_elements == 6]
        return six[0] if six else min(others, key=lambda r: r.initial_elements or 0)

    def compared(self):
        """Coarse uniform, reference and adaptive runs: the runs of Figs. 10-12 and 14."""
        return [r for r in [self.coarse, self.reference] + self.adaptive if r is not None]


def draw_order(runs):
    """The reference (dashed black) last, so that it stays visible on top of curves close to it."""
    return sorted(runs, key=lambda r: r.linestyle == "--")


# --- Figures ------------------------------------------------------------------------------------

class Skip(Exception):
    """A figure's inputs are missing."""


def save(fig, path):
    fig.savefig(path, dpi=150)
    plt.close(fig)


def plot_time_series(ax, runs, value, ylabel, mark_merges=False):
    for r in draw_order(runs):
        ax.plot(r.t, value(r), color=r.color, linestyle=r.linestyle,
                linewidth=1.3 if r.linestyle == "--" else 1.5, label=r.label)
        if mark_merges:
            for k, e in enumerate(r.merges):
                ax.axvline(e["t"], color=r.color, linestyle=":", linewidth=1.0, alpha=0.8,
                           label="merges, %s" % r.label if k == 0 else None)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)


def plot_element_count(ax, runs):
    """Element count over time, the time average in the legend; a single run's area shaded as in the
    paper's Fig. 8 (its area divided by the duration is the average)."""
    for r in runs:
        n = r.history["elements"]
        ax.plot(r.t, n, color=r.color, linewidth=1.5,
                label="%s: time average %.2f" % (r.label, r.element_count_average()))
        if len(runs) == 1:
            ax.fill_between(r.t, n, color=r.color, alpha=0.15)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("number of elements [-]")
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)


def tip_panels(path, runs, title, quantities):
    """A figure of two panels over time, one per (value function, y label) in quantities."""
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6), layout="constrained")
    for ax, (letter, (value, ylabel)) in zip(axes, zip("ab", quantities)):
        plot_time_series(ax, runs, value, ylabel)
        ax.set_title("(%s) %s direction" % (letter, "x" if letter == "a" else "y"), loc="left")
    axes[0].legend(fontsize=8)
    fig.suptitle(title)
    save(fig, path)


DISPLACEMENT = [(lambda r: r.tip_displacement("x"), "tip displacement $x_{tip}(t) - x_{tip}(0)$ [m]"),
                (lambda r: r.tip_displacement("y"), "tip displacement $y_{tip}(t) - y_{tip}(0)$ [m]")]
VELOCITY = [(lambda r: r.history["tip_vx"], "tip velocity $\\dot x_{tip}$ [m/s]"),
            (lambda r: r.history["tip_vy"], "tip velocity $\\dot y_{tip}$ [m/s]")]


def draw_configuration(ax, group, color, label, marker="o", linestyle="-", markersize=3.5, shape=None):
    """The cable's centre line (from shape.csv when given, else straight lines between the nodes) with the
    element nodes marked."""
    order = np.argsort(group["s"], kind="stable")
    if shape is not None:
        along = np.argsort(shape["s"], kind="stable")
        ax.plot(shape["x"][along], shape["y"][along], color=color, linestyle=linestyle, linewidth=1.2, label=label)
        ax.plot(group["x"][order], group["y"][order], color=color, linestyle="none", marker=marker,
                markersize=markersize)
    else:
        ax.plot(group["x"][order], group["y"][order], color=color, linestyle=linestyle, linewidth=1.2,
                marker=marker, markersize=markersize, label=label)


def configuration_axes(ax):
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.3)


def fig07(study, path):
    runs = study.adaptive or ([study.reference] if study.reference else [])
    runs = [r for r in runs if r.snapshots]
    if not runs:
        raise Skip("no run with snapshots.csv rows")
    fig, axes = plt.subplots(1, len(runs), figsize=(6.4 * len(runs), 6.8), squeeze=False,
                             layout="constrained")
    times = sorted({round(t, 9) for r in runs for t, _ in r.snapshots})
    cmap = plt.get_cmap(SNAPSHOT_CMAP)
    colors = {t: cmap(k / max(1, len(times) - 1) * 0.9) for k, t in enumerate(times)}
    for ax, r in zip(axes[0], runs):
        for t, group in r.snapshots:
            count = group["x"].size - 1
            draw_configuration(ax, group, colors[round(t, 9)], "t = %.2f s (%d elements)" % (t, count),
                               shape=r.shape_at(t))
        configuration_axes(ax)
        ax.set_title(r.label + ("\n(element nodes marked)" if r.shape else
                                "\n(nodes marked, joined by straight lines)"), fontsize=10)
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    fig.suptitle("Configurations of the cable at the snapshot times (cf. the paper's Fig. 7)")
    save(fig, path)


def fig08(study, path):
    if not study.adaptive:
        raise Skip("no adaptive run")
    fig, ax = plt.subplots(figsize=(8, 4.6), layout="constrained")
    plot_element_count(ax, study.adaptive)
    ax.legend(fontsize=9)
    ax.set_title("Number of elements of the adaptive mesh (cf. the paper's Fig. 8)")
    save(fig, path)


def fig09(study, path):
    if not study.uniform:
        raise Skip("no uniform run")
    tip_panels(path, study.uniform, "Tip displacement of the uniform meshes (cf. the paper's Fig. 9)",
               DISPLACEMENT)


def fig10(study, path):
    runs = study.compared()
    if not runs:
        raise Skip("no run")
    tip_panels(path, runs, "Tip displacement (cf. the paper's Fig. 10)", DISPLACEMENT)


def fig11(study, path):
    runs = study.compared()
    if not runs:
        raise Skip("no run")
    tip_panels(path, runs, "Tip velocity (cf. the paper's Fig. 11)", VELOCITY)


def fig12(study, path):
    runs = study.compared()
    times = [t for t in COMPARED_TIMES if any(r.snapshot_at(t) is not None for r in runs)]
    if not times:
        raise Skip("no snapshot at %s s" % ", ".join("%g" % t for t in COMPARED_TIMES))
    fig, axes = plt.subplots(1, len(times), figsize=(5.2 * len(times), 5.2), squeeze=False,
                             layout="constrained")
    for ax, t in zip(axes[0], times):
        for r in draw_order(runs):
            group = r.snapshot_at(t)
            if group is not None:
                reference = r.linestyle == "--"
                draw_configuration(ax, group, r.color, r.label, marker="x" if reference else "o",
                                   linestyle=r.linestyle, markersize=4 if reference else 3.5,
                                   shape=r.shape_at(t))
        configuration_axes(ax)
        ax.set_title("t = %.2f s" % t)
    axes[0][0].legend(fontsize=8, loc="lower left")
    fig.suptitle("Configurations compared (element nodes marked; cf. the paper's Fig. 12)")
    save(fig, path)


def fig13(study, path):
    if not study.runs:
        raise Skip("no run")
    fig, ax = plt.subplots(figsize=(9, 5), layout="constrained")
    plot_time_series(ax, study.runs, Run.system_energy, ENERGY_LABEL, mark_merges=True)
    ax.legend(fontsize=8)
    ax.set_title("System energy; dotted lines: merge times (cf. the paper's Fig. 13)")
    save(fig, path)


def fig14(study, path):
    runs = [r for r in study.compared() if r.curvature_at(CURVATURE_TIME) is not None]
    if not runs:
        raise Skip("no curvature.csv rows at t = %g s" % CURVATURE_TIME)
    fig, ax = plt.subplots(figsize=(9, 4.8), layout="constrained")
    for r in draw_order(runs):
        group = r.curvature_at(CURVATURE_TIME)
        # File order: element by element, so the two samples at a node draw the jump as a vertical step.
        ax.plot(group["s"], group["curvature"], color=r.color, linestyle=r.linestyle, linewidth=1.4,
                label=r.label)
    ax.set_xlabel("material coordinate s [m]")
    ax.set_ylabel("curvature [1/m]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=9)
    ax.set_title("Curvature along the cable at t = %g s; vertical steps are jumps at nodes "
                 "(cf. the paper's Fig. 14)" % CURVATURE_TIME, fontsize=10)
    save(fig, path)


def fig15(study, path):
    if study.plain is None or study.continuity is None:
        raise Skip("needs an adaptive run with --merge plain and one with --merge continuity")
    pair = [study.plain, study.continuity]
    with_reference = pair + ([study.reference] if study.reference else [])
    fig, axes = plt.subplots(2, 2, figsize=(12, 8.5), layout="constrained")
    (a, b), (c, d) = axes
    plot_time_series(a, with_reference, Run.system_energy, ENERGY_LABEL, mark_merges=True)
    a.set_title("(a) system energy; dotted lines: merge times", loc="left")
    a.legend(fontsize=8)
    plot_element_count(b, pair)
    b.legend(fontsize=8)
    b.set_title("(b) number of elements", loc="left")
    for ax, letter, (value, ylabel) in zip((c, d), "cd", DISPLACEMENT):
        plot_time_series(ax, with_reference, value, ylabel)
        ax.set_title("(%s) tip displacement in %s" % (letter, "x" if letter == "c" else "y"), loc="left")
    c.legend(fontsize=8)
    fig.suptitle("Continuity-optimised merge (cf. the paper's Fig. 15)")
    save(fig, path)


FIGURES = [("fig07_configurations.png", fig07),
           ("fig08_element_count.png", fig08),
           ("fig09_uniform_convergence.png", fig09),
           ("fig10_tip_displacement.png", fig10),
           ("fig11_tip_velocity.png", fig11),
           ("fig12_configurations_compared.png", fig12),
           ("fig13_energy.png", fig13),
           ("fig14_curvature_1p5s.png", fig14),
           ("fig15_continuity.png", fig15)]


# --- Summary ------------------------------------------------------------------------------------

def tip_distance_to(run, reference):
    """(max over time of |r_tip - r_tip,ref|, time of the max) on the run's output times within the
    reference's time range, the reference interpolated linearly; None if the ranges do not overlap."""
    t = run.t
    inside = (t >= reference.t[0] - TIME_TOLERANCE) & (t <= reference.t[-1] + TIME_TOLERANCE)
    if not inside.any():
        return None
    t = t[inside]
    dx = run.history["tip_x"][inside] - np.interp(t, reference.t, reference.history["tip_x"])
    dy = run.history["tip_y"][inside] - np.interp(t, reference.t, reference.history["tip_y"])
    distance = np.hypot(dx, dy)
    k = int(np.nanargmax(distance)) if np.isfinite(distance).any() else 0
    return float(distance[k]), float(t[k])


ROOT_DOMAIN = 0.5  # [m], the paper's "root domain" (sect. 8.1.1)


def element_length_range(run):
    """(smallest, largest) element length over the run: the initial uniform length, halves of divided
    elements and merged lengths, from events.csv; None without an initial element count."""
    if run.initial_elements is None or not run.history["t"].size:
        return None
    snapshots = run.snapshots
    if snapshots:
        s = np.sort(snapshots[0][1]["s"])
        initial = [float(x) for x in np.diff(s)] if s.size > 1 else []
    else:
        initial = []
    lengths = initial + [e["length"] / 2 for e in run.divisions] + [e["length"] for e in run.merges]
    lengths = [x for x in lengths if math.isfinite(x) and x > 0]
    return (min(lengths), max(lengths)) if lengths else None


def count_in(group, start, end):
    """Number of elements whose nodes both lie in [start, end] (material coordinates of a snapshot)."""
    s = np.sort(group["s"])
    tolerance = 1e-9 * max(1.0, float(s[-1]))
    return int(sum(1 for a, b in zip(s[:-1], s[1:]) if a >= start - tolerance and b <= end + tolerance))


def summary(study):
    lines = ["Falling-cable study: %d run(s)" % len(study.runs)]
    ref = study.reference
    lines.append("reference (the finest uniform run): %s" % (("%s [folder %s]" % (ref.label, ref.name))
                                                             if ref else "none (no uniform run)"))
    for r in study.runs:
        h = r.history
        n = h["elements"]
        lines.append("")
        lines.append("%s  [folder %s, %s mesh, %s support, status %s]" % (r.label, r.name, r.mesh, r.support,
                                                                           r.status))
        lines.append("  tip at t = %.4g s: x = %.6f m, y = %.6f m" % (r.t[-1], h["tip_x"][-1], h["tip_y"][-1]))
        lines.append("  elements: time average %.3f, min %d, max %d" % (r.element_count_average(),
                                                                      int(np.nanmin(n)), int(np.nanmax(n))))
        if r.wall_time is not None:
            lines.append("  integration wall time %.3g s for %s steps" % (r.wall_time, r.steps))
        if r.adaptive:
            lines.append("  mesh changes: %d divisions, %d merges" % (len(r.divisions), len(r.merges)))
            lengths = element_length_range(r)
            if lengths:
                lines.append("  smallest element %.6g m, largest %.6g m (over the run, from events.csv)" % lengths)
            root = ["%d at %g s" % (count_in(group, 0.0, ROOT_DOMAIN), t) for t in COMPARED_TIMES
                    for group in [r.snapshot_at(t)] if group is not None]
            if root:
                lines.append("  elements in the root domain 0-%g m: %s" % (ROOT_DOMAIN, ", ".join(root)))
            if r.merges:
                lines.append("  merge times [s]: " + ", ".join("%.4g" % e["t"] for e in r.merges))
                jumps = [(abs(e["energy_after"] - e["energy_before"]), e["t"]) for e in r.merges
                         if math.isfinite(e.get("energy_after", math.nan))
                         and math.isfinite(e.get("energy_before", math.nan))]
                if jumps:
                    jump, at = max(jumps)
                    lines.append("  largest |energy_after - energy_before| at a merge: %.4g J (t = %.4g s)"
                                 % (jump, at))
        if ref is not None:
            if r is ref:
                lines.append("  max tip distance to the reference: 0 (this is the reference)")
            else:
                d = tip_distance_to(r, ref)
                if d is None:
                    lines.append("  max tip distance to the reference: no common times")
                else:
                    lines.append("  max tip distance |r_tip - r_tip,ref| to %s: %.4g m (at t = %.4g s)"
                                 % (ref.label, d[0], d[1]))
    return "\n".join(lines) + "\n"


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) == 2 else 2
    out_dir = argv[1]
    if not os.path.isdir(out_dir):
        print("plot_study: %s is not a folder" % out_dir, file=sys.stderr)
        return 2
    runs = load_runs(out_dir)
    if not runs:
        print("plot_study: no sub-folder of %s has a history.csv and a run.json" % out_dir, file=sys.stderr)
        return 1
    study = Study(runs)
    figures = os.path.join(out_dir, "figures")
    os.makedirs(figures, exist_ok=True)
    failures = 0
    for name, make in FIGURES:
        path = os.path.join(figures, name)
        try:
            make(study, path)
            print("plot_study: wrote %s" % path)
        except Skip as reason:
            plt.close("all")
            print("plot_study: skipped %s: %s" % (name, reason))
        except Exception:  # one broken figure must not cost the others
            plt.close("all")
            failures += 1
            print("plot_study: FAILED %s:\n%s" % (name, traceback.format_exc()), file=sys.stderr)
    text = summary(study)
    with open(os.path.join(figures, "summary.txt"), "w") as f:
        f.write(text)
    print()
    print(text, end="")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
