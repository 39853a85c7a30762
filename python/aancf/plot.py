"""The figures of a run at a glance (matplotlib): tip path, energies, element count, configuration snapshots
coloured by curvature or tension, envelopes, and an animation of the snapshots. Each function takes a
:class:`aancf.Result` and an optional matplotlib Axes, and returns the Axes (or the file written)."""
import shutil

import numpy as np


def _axes(ax):
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    return plt.figure().add_subplot()


def tip_path(result, ax=None):
    """The tip's path (history.csv's tip_x, tip_y) [m]."""
    ax = _axes(ax)
    h = result.history
    ax.plot(h["tip_x"], h["tip_y"])
    ax.set_xlabel("tip x [m]")
    ax.set_ylabel("tip y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    return ax


def energies(result, ax=None):
    """The energies of history.csv over time [J]: kinetic, strain, gravity's work, dissipated, and their total."""
    ax = _axes(ax)
    h = result.history
    for name in ("kinetic", "strain", "gravity", "dissipated", "total"):
        if name in h:
            ax.plot(h["t"], h[name], label=name)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("energy [J]")
    ax.legend()
    return ax


def elements(result, ax=None):
    """The element count over time (an adaptive mesh's)."""
    ax = _axes(ax)
    h = result.history
    ax.step(h["t"], h["elements"], where="post")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("elements")
    return ax


def _snapshot_frames(result):
    """[(t, x, y, colour values or None)] of shape.csv (with curvature.csv's curvature where it has the same
    points), else snapshots.csv's nodes."""
    shape = result.shape if result.shape is not None and len(result.shape) else None
    table = shape if shape is not None else result.snapshots
    if table is None or not len(table):
        raise ValueError("plot: the run wrote no snapshots (set [output] snapshots)")
    curvature = result.curvature
    frames = []
    for t in np.unique(table["t"]):
        rows = table["t"] == t
        colour = None
        if curvature is not None and len(curvature):
            crows = curvature["t"] == t
            if crows.sum() == rows.sum():
                colour = curvature["curvature"][crows]
        frames.append((t, table["x"][rows], table["y"][rows], colour))
    return frames


def snapshots(result, ax=None, color="curvature"):
    """The configuration at each snapshot time [m], coloured by the curvature [1/m] where the run wrote it
    (color="curvature") or by the axial force [N] of the final configuration (color="tension")."""
    from matplotlib.collections import LineCollection

    ax = _axes(ax)
    lines, values = [], []
    if color == "tension":
        c = result.configuration
        points = np.column_stack([c["x"], c["y"]])
        lines = [points[k: k + 2] for k in range(len(points) - 1)]
        values = list(0.5 * (c["axial_force"][:-1] + c["axial_force"][1:]))
        label = "axial force [N]"
    else:
        for _, x, y, colour in _snapshot_frames(result):
            points = np.column_stack([x, y])
            lines += [points[k: k + 2] for k in range(len(points) - 1)]
            values += list(np.abs(0.5 * (colour[:-1] + colour[1:])) if colour is not None else np.zeros(len(x) - 1))
        label = "|curvature| [1/m]"
    collection = LineCollection(lines, array=np.asarray(values), cmap="viridis")
    ax.add_collection(collection)
    ax.autoscale()
    ax.set_aspect("equal", adjustable="datalim")
    ax.figure.colorbar(collection, ax=ax, label=label)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    return ax


def envelope(result, ax=None, column=None):
    """envelope.csv: the range over the output times of each quantity along s (the first one after s, or column)."""
    ax = _axes(ax)
    e = result.envelope
    if e is None:
        raise ValueError("plot: the run wrote no envelope (set [output] envelope)")
    names = [c for c in e.columns if c.endswith("_min")]
    name = column or (names[0][: -len("_min")] if names else None)
    if name is None:
        raise ValueError(f"plot: envelope.csv has no <quantity>_min column: {e.columns}")
    ax.fill_between(e["s"], e[name + "_min"], e[name + "_max"], alpha=0.4)
    ax.set_xlabel("s [m]")
    ax.set_ylabel(name)
    return ax


def animate(result, path, fps=20):
    """An animation of the snapshots into ``path``: a GIF with Pillow's writer, an mp4 where ffmpeg is on the
    machine (a path ending in .mp4). Returns the path."""
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, FFMpegWriter, PillowWriter

    frames = _snapshot_frames(result)
    figure, ax = plt.subplots()
    xs = np.concatenate([f[1] for f in frames])
    ys = np.concatenate([f[2] for f in frames])
    margin = 0.05 * max(np.ptp(xs), np.ptp(ys), 1e-9)
    ax.set_xlim(xs.min() - margin, xs.max() + margin)
    ax.set_ylim(ys.min() - margin, ys.max() + margin)
    ax.set_aspect("equal")
    (line,) = ax.plot([], [])
    title = ax.set_title("")

    def draw(k):
        t, x, y, _ = frames[k]
        line.set_data(x, y)
        title.set_text(f"t = {t:g} s")
        return line, title

    movie = FuncAnimation(figure, draw, frames=len(frames), blit=False)
    path = str(path)
    if path.endswith(".mp4"):
        if shutil.which("ffmpeg") is None:
            raise RuntimeError("plot.animate: an mp4 needs ffmpeg on the PATH (or write a .gif)")
        movie.save(path, writer=FFMpegWriter(fps=fps))
    else:
        movie.save(path, writer=PillowWriter(fps=fps))
    plt.close(figure)
    return path
