#!/usr/bin/env python3
"""Checks of the example programs that a CMake script cannot make (signals, file-size limits, numbers).

    program_checks.py interrupt PROGRAM OUT SIGNAL   a signal mid-run: exit 128 + N, valid files, "interrupted"
    program_checks.py full-disk PROGRAM OUT          ulimit -f: exit 1, the file and error named, whole rows
    program_checks.py existing PROGRAM OUT           a run folder is refused, --overwrite clears it
    program_checks.py probes PROGRAM OUT             falling_cable --probes: probes.csv against history.csv
    program_checks.py taut-pulse PROGRAM OUT         taut_pulse: files, the left end's y(t), the wave speed
    program_checks.py health PROGRAM OUT             the health monitors on the paper's benchmark
    program_checks.py spatial PROGRAM OUT            falling_cable --dim 3: the spatial files; the paper's
                                                     benchmark in space equals the planar run; S3's energy

Python's standard library only. Exits non-zero with a message on the first failed check.
"""
import csv
import json
import math
import os
import resource
import shutil
import signal
import subprocess
import sys
import time

HEADERS = {
    "history.csv": "t,elements,tip_x,tip_y,tip_vx,tip_vy,kinetic,strain,gravity,dissipated,total",
    "events.csv": "t,action,element,x0,x1,length,dq_d0,dq_d1,energy_before,energy_after",
    "snapshots.csv": "t,node,s,x,y",
    "curvature.csv": "t,s,curvature",
    "shape.csv": "t,s,x,y",
    "probes.csv": "t,s,x,y",
}
# --dim 3 (program.hpp): the positions and the tip velocity with z
SPATIAL_HEADERS = dict(HEADERS, **{
    "history.csv": "t,elements,tip_x,tip_y,tip_z,tip_vx,tip_vy,tip_vz,kinetic,strain,gravity,dissipated,total",
    "snapshots.csv": "t,node,s,x,y,z",
    "shape.csv": "t,s,x,y,z",
    "probes.csv": "t,s,x,y,z",
})


def fail(message):
    print("FAILED: " + message, file=sys.stderr)
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)


def fresh(out):
    shutil.rmtree(out, ignore_errors=True)


def run(program, args, out, **kwargs):
    command = [program] + args + ["--out", out]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300, **kwargs)
    return result.returncode, result.stdout + result.stderr, " ".join(command)


def read_report(out):
    path = os.path.join(out, "run.json")
    check(os.path.exists(path), "no " + path)
    with open(path) as f:
        return json.load(f)


def headers_of(out):
    """The documented headers of the run in `out`: planar, or spatial where its run.json says "dim": 3."""
    path = os.path.join(out, "run.json")
    if os.path.exists(path):
        with open(path) as f:
            if json.load(f).get("dim", 2) == 3:
                return SPATIAL_HEADERS
    return HEADERS


def read_csv(out, name):
    """The rows of a documented CSV file, after checking its header and that every row is whole: ends with a
    newline, has the header's number of fields, and holds numbers (events.csv: its action column a word)."""
    path = os.path.join(out, name)
    check(os.path.exists(path), "no " + path)
    headers = headers_of(out)
    with open(path, newline="") as f:
        text = f.read()
    check(text.endswith("\n"), path + " ends in the middle of a row")
    lines = text.splitlines()
    check(lines and lines[0] == headers[name], path + ": header is " + (lines[0] if lines else "missing") +
          ", expected " + headers[name])
    fields = headers[name].split(",")
    rows = []
    for number, line in enumerate(lines[1:], start=2):
        values = line.split(",")
        check(len(values) == len(fields), "%s line %d has %d fields, expected %d: %s" %
              (path, number, len(values), len(fields), line))
        row = {}
        for key, value in zip(fields, values):
            if key == "action":
                check(value in ("divide", "merge"), "%s line %d: action %r" % (path, number, value))
                row[key] = value
            else:
                try:
                    row[key] = float(value)
                except ValueError:
                    fail("%s line %d: %r is not a number" % (path, number, value))
                check(math.isfinite(row[key]), "%s line %d: %r is not finite" % (path, number, value))
        rows.append(row)
    return rows


def check_all_csv(out, names=("history.csv", "events.csv", "snapshots.csv", "curvature.csv", "shape.csv")):
    return {name: read_csv(out, name) for name in names}


def interrupt(program, out, signal_name):
    """A long run, interrupted after its first output rows: run.json said "running" before, says
    "interrupted" after, with exit status 128 + the signal number; every CSV holds whole rows."""
    number = getattr(signal, signal_name)
    fresh(out)
    # 400,000 steps of 24 elements: many seconds even in an optimised build; it is stopped long before
    args = ["--elements", "24", "--t-end", "100", "--output-every", "0.01", "--snapshots", "0.02,0.05"]
    process = subprocess.Popen([program] + args + ["--out", out], stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True)
    history = os.path.join(out, "history.csv")
    deadline = time.time() + 120
    rows = 0
    while time.time() < deadline and process.poll() is None:
        if os.path.exists(history):
            with open(history) as f:
                rows = sum(1 for _ in f)
            if rows > 10:
                break
        time.sleep(0.05)
    check(process.poll() is None, "the run ended before it could be interrupted")
    check(rows > 10, "no rows in history.csv after 120 s")
    report = read_report(out)
    check(report["status"] == "running", "run.json during the run says %r, expected 'running'" % report["status"])
    check(report["parameters"]["t_end"] == 100, "run.json during the run lacks the parameters")
    process.send_signal(number)
    output, _ = process.communicate(timeout=120)
    check(process.returncode == 128 + number, "exit status %d after %s, expected %d; output:\n%s" %
          (process.returncode, signal_name, 128 + number, output))
    check(signal_name in output, "the message does not name %s:\n%s" % (signal_name, output))
    report = read_report(out)
    check(report["status"] == "interrupted", "run.json says %r, expected 'interrupted'" % report["status"])
    check(report.get("signal") == number, "run.json signal %r, expected %d" % (report.get("signal"), number))
    files = check_all_csv(out)
    last = files["history.csv"][-1]["t"]
    check(0 < last <= report["final_time"] < 100, "history ends at %g, run.json final_time %g" %
          (last, report["final_time"]))
    check(len(files["snapshots.csv"]) == 2 * 25, "snapshots.csv: %d rows, expected 2 snapshots of 25 nodes" %
          len(files["snapshots.csv"]))
    print("%s: exit %d at t = %g s, %d history rows, every file whole" %
          (signal_name, process.returncode, report["final_time"], len(files["history.csv"])))


def full_disk(program, out):
    """Files limited to 32 KiB (ulimit -f): history.csv (301 rows of about 150 bytes) outgrows it, the run
    stops with exit 1 naming the file and the error, and never says "completed"."""
    fresh(out)
    limit = 32 * 1024

    def limit_file_size():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    status, output, command = run(program, ["--elements", "6"], out, preexec_fn=limit_file_size)
    check(status == 1, "`%s` with ulimit -f: exit status %d, expected 1; output:\n%s" % (command, status, output))
    check("history.csv" in output and os.strerror(27) in output,  # EFBIG: "File too large"
          "the message does not name history.csv and '%s':\n%s" % (os.strerror(27), output))
    report = read_report(out)
    check(report["status"] == "failed", "run.json says %r, expected 'failed'" % report["status"])
    check("history.csv" in report.get("error", ""), "run.json error %r" % report.get("error"))
    rows = read_csv(out, "history.csv")
    check(os.path.getsize(os.path.join(out, "history.csv")) <= limit, "history.csv is larger than the limit")
    print("ulimit -f %d: exit 1, '%s'; history.csv keeps %d whole rows" %
          (limit // 1024, output.strip().splitlines()[-1], len(rows)))


def existing(program, out):
    """A folder that holds run.json is refused (exit 2, naming --overwrite, nothing touched); --overwrite
    removes the outputs of the earlier run (a stale VTK frame) and keeps files of other names."""
    fresh(out)
    os.makedirs(os.path.join(out, "vtk"))
    earlier = '{"status": "completed", "program": "earlier"}\n'
    for name, text in (("run.json", earlier), ("vtk/cable_0099.vtp", "<stale/>\n"), ("notes.txt", "mine\n")):
        with open(os.path.join(out, name), "w") as f:
            f.write(text)
    short = ["--elements", "6", "--t-end", "0.02"]
    status, output, command = run(program, short, out)
    check(status == 2, "`%s` into an earlier run: exit %d, expected 2; output:\n%s" % (command, status, output))
    check("--overwrite" in output and "run.json" in output, "the message does not name --overwrite:\n" + output)
    with open(os.path.join(out, "run.json")) as f:
        check(f.read() == earlier, "the refused run changed run.json")
    check(not os.path.exists(os.path.join(out, "history.csv")), "the refused run wrote history.csv")
    status, output, command = run(program, short + ["--overwrite"], out)
    check(status == 0, "`%s`: exit %d; output:\n%s" % (command, status, output))
    check(read_report(out)["status"] == "completed", "run.json after --overwrite is not 'completed'")
    check(not os.path.exists(os.path.join(out, "vtk", "cable_0099.vtp")), "--overwrite kept a stale VTK frame")
    check(os.path.exists(os.path.join(out, "notes.txt")), "--overwrite removed a file the run does not write")
    check(len(read_csv(out, "history.csv")) == 3, "history.csv after --overwrite: not 3 rows")
    print("refused with exit 2; --overwrite cleared the earlier outputs")


def probes(program, out):
    """falling_cable --probes 0,1.5,3: one row per probe and output time; s = 0 stays at the clamp, and
    s = 3 (the tip, interpolated at the element's end) equals history.csv's tip to round-off."""
    fresh(out)
    status, output, command = run(program, ["--elements", "6", "--t-end", "0.2", "--probes", "0,1.5,3"], out)
    check(status == 0, "`%s`: exit %d; output:\n%s" % (command, status, output))
    history = read_csv(out, "history.csv")
    rows = read_csv(out, "probes.csv")
    check(len(rows) == 3 * len(history), "probes.csv has %d rows, expected 3 per output time (%d)" %
          (len(rows), 3 * len(history)))
    for k, h in enumerate(history):
        p0, p1, p2 = rows[3 * k:3 * k + 3]
        check([p0["s"], p1["s"], p2["s"]] == [0, 1.5, 3] and p0["t"] == p2["t"] == h["t"], "probes.csv row order")
        check(abs(p0["x"]) < 1e-12 and abs(p0["y"]) < 1e-12, "the clamped end moved: %r" % p0)
        # the interpolated end point equals the nodal coordinates up to the shape functions' round-off
        check(abs(p2["x"] - h["tip_x"]) < 1e-9 and abs(p2["y"] - h["tip_y"]) < 1e-9,
              "probe s = 3 (%g, %g) differs from the tip (%g, %g) at t = %g" %
              (p2["x"], p2["y"], h["tip_x"], h["tip_y"], h["t"]))
    check(min(r["y"] for r in rows if r["s"] == 3) < -0.1, "the tip did not fall")
    print("probes.csv: %d rows, s = 3 equals the tip to 1e-9 m" % len(rows))


def centroid_time(rows, s):
    """Time centroid int t y dt / int y dt and int y dt of a probe's y(t) (trapezoidal rule)."""
    series = [(r["t"], r["y"]) for r in rows if r["s"] == s]
    area = moment = 0.0
    for (t0, y0), (t1, y1) in zip(series, series[1:]):
        area += (t1 - t0) * (y0 + y1) / 2
        moment += (t1 - t0) * (t0 * y0 + t1 * y1) / 2
    return moment / area, area


def taut_pulse(program, out):
    # 1. a short run with the defaults writes every documented file; probes.csv at 0.75, 1.5, 2.25 m
    fresh(out)
    status, output, command = run(program, ["--t-end", "0.005"], out)
    check(status == 0, "`%s`: exit %d; output:\n%s" % (command, status, output))
    files = check_all_csv(out, tuple(HEADERS))
    history, rows = files["history.csv"], files["probes.csv"]
    check(len(history) == 11, "history.csv: %d rows, expected 11 (every 5e-4 s from 0 to 0.005)" % len(history))
    check(len(rows) == 3 * len(history) and sorted({r["s"] for r in rows}) == [0.75, 1.5, 2.25],
          "probes.csv: %d rows at s = %r" % (len(rows), sorted({r["s"] for r in rows})))
    check(all(abs(h["tip_x"] - 3.003) < 1e-12 and abs(h["tip_y"]) < 1e-12 for h in history),
          "the tip (the pinned right end) is not at (3.003, 0)")
    report = read_report(out)
    check(report["status"] == "completed" and report["parameters"]["elements"] == 12, "run.json: " + str(report))
    check(report["health"]["healthy"], "the default pulse is reported unhealthy: %r" % report["health"])

    # 2. the left end follows y(t) = 0.05 sin^2(pi t / 0.02) for t <= 0.02 s, 0 after, at x = 0: a position
    #    constraint of the index-3 DAE, met to round-off (1e-9 m is far above it, far below the 0.05 m motion)
    fresh(out)
    status, output, command = run(program, ["--t-end", "0.03", "--probes", "0"], out)
    check(status == 0, "`%s`: exit %d; output:\n%s" % (command, status, output))
    worst = 0.0
    for r in read_csv(out, "probes.csv"):
        t = r["t"]
        expected = 0.05 * math.sin(math.pi * t / 0.02) ** 2 if t <= 0.02 else 0.0
        worst = max(worst, abs(r["y"] - expected), abs(r["x"]))
    check(worst < 1e-9, "the left end is %g m off (0, y(t))" % worst)

    # 3. the wave speed. A small pulse (a = 1 mm) is linear: the time centroid of y at material point s moves
    #    with 1 / k'(0) = c = sqrt(T / (rho A)) = sqrt(E eps0 / rho) (group velocity at zero frequency; the
    #    bending term, EI k^4, and the Kelvin-Voigt damping change only higher orders in k), whatever the
    #    dispersion does to the peak, as long as the whole signal passes before t-end. Measured from the
    #    prescribed end (centroid 0.01 s) to s = 0.375 and 0.75 m on 48 elements: 0.03 % and 0.44 % above c
    #    (the rest of the signal at 0.75 m after 0.1 s, 0.4 % of its area; the nonlinear rise of the tension,
    #    6.4 (a / 0.05 m)^2 eps0, adds 0.13 %); 1 % allows that. Also int y dt is carried unchanged
    #    (a tau / 2 = 1e-5 m s): checked to 1 %.
    fresh(out)
    args = ["--pulse-amplitude", "1e-3", "--elements", "48", "--t-end", "0.1", "--output-every", "1e-4",
            "--probes", "0,0.375,0.75"]
    status, output, command = run(program, args, out)
    check(status == 0, "`%s`: exit %d; output:\n%s" % (command, status, output))
    rows = read_csv(out, "probes.csv")
    c = math.sqrt(2e9 * 1e-3 / 7800)
    t0, area0 = centroid_time(rows, 0.0)
    check(abs(t0 - 0.01) < 1e-6 and abs(area0 - 1e-5) < 1e-9, "the left end's centroid %g s, area %g" % (t0, area0))
    for s in (0.375, 0.75):
        t, area = centroid_time(rows, s)
        speed = s / (t - t0)
        print("s = %g m: centroid at %.6f s, wave speed %.4f m/s (c = %.4f m/s), int y dt = %.4g m s" %
              (s, t, speed, c, area))
        check(abs(speed / c - 1) < 0.01, "the pulse travels at %g m/s to s = %g, expected c = %g m/s" % (speed, s, c))
        check(abs(area / 1e-5 - 1) < 0.01, "int y dt at s = %g is %g, expected 1e-5 m s" % (s, area))


def health(program, out):
    """The paper's benchmark stays healthy under --strict (uniform 6, adaptive with both merges, 3 s); the
    undamped adaptive plain-merge run is flagged: --strict stops it with status "unhealthy" (exit 3) at the
    first merge that breaks the energy balance (0.41 s; it fails on its own at 1.83 s after 29,494 mesh
    changes, at 1.53 s after 25,971 before the Newton start's shorter fits after a mesh change), and
    without --strict it warns on stderr and in run.json, the churn monitor too by 1 s (measured from
    0.76 s; when the churn of this undamped run starts depends on the last digits of its Newton
    iterates: it moved from 0.76 s to 0.89 s when Newton's tolerance was restated in the position norm, and
    back to 0.76 s with the quadratic and fitted Newton starts)."""
    for name, args, worst in (("uniform6", ["--elements", "6"], 1e-3),
                              ("plain", ["--mesh", "adaptive", "--merge", "plain"], 0.2),
                              ("continuity", ["--mesh", "adaptive", "--merge", "continuity"], 0.01)):
        folder = os.path.join(out, name)
        fresh(folder)
        status, output, command = run(program, args + ["--strict"], folder)
        check(status == 0, "`%s`: exit %d; output:\n%s" % (command, status, output))
        h = read_report(folder)["health"]
        e = h["energy_balance"]["max_relative_error"]
        rate = h["mesh_change_rate"]["max_changes_per_step"]
        # measured: 3e-5 (uniform), 0.134 (plain merge: its energy jumps), 0.0008 (continuity); the bounds
        # here are those figures with a margin, below the 0.25 threshold
        check(h["healthy"] and e < worst and rate <= 0.05, "%s: health %r" % (name, h))
        print("%s: healthy, energy error %.3g of the peak, at most %.3g mesh changes per step" % (name, e, rate))
    # the preset's initial passes at t = 0 are set-up, not churn. At TOL 1e-5 they make 46 changes before the first
    # step: over a window of 50 steps that read as 0.92 per step at the first one while they were counted (exit 3
    # under --strict with a threshold of 0.6); the run's own changes after them reach 0.38 per step (measured), and
    # the threshold lies between the two with a margin of 1.5 either way
    folder = os.path.join(out, "preset_initial_passes")
    fresh(folder)
    status, output, command = run(program, ["--mesh", "adaptive", "--preset", "recommended", "--tolerance", "1e-5",
                                            "--t-end", "0.2", "--mesh-change-window", "50",
                                            "--max-mesh-change-rate", "0.6", "--strict"], folder)
    check(status == 0, "`%s`: exit %d; output:\n%s" % (command, status, output))
    initial = sum(1 for row in read_csv(folder, "events.csv") if row["t"] == 0)
    h = read_report(folder)["health"]
    rate = h["mesh_change_rate"]["max_changes_per_step"]
    check(initial > 0.6 * 50 and h["healthy"] and rate < 0.6, "%d changes at t = 0; health %r" % (initial, h))
    print("preset's initial passes: %d changes at t = 0, healthy, at most %.3g changes per step after them" %
          (initial, rate))
    folder = os.path.join(out, "undamped_plain_strict")
    fresh(folder)
    undamped = ["--damping", "0", "--mesh", "adaptive", "--merge", "plain", "--t-end", "1.5"]
    status, output, command = run(program, undamped + ["--strict"], folder)
    check(status == 3, "`%s`: exit %d, expected 3; output:\n%s" % (command, status, output))
    check("unhealthy" in output and "--max-energy-error" in output, "the message does not say why:\n" + output)
    report = read_report(folder)
    check(report["status"] == "unhealthy", "run.json says %r, expected 'unhealthy'" % report["status"])
    at = report["health"]["energy_balance"]["exceeded_at"]
    check(at is not None and at < 0.5 and report["final_time"] < 0.5,
          "flagged at %r, stopped at %g s: expected before 0.5 s" % (at, report["final_time"]))
    check_all_csv(folder)
    print("undamped plain merge, --strict: exit 3 at t = %g s (energy balance exceeded at %g s)" %
          (report["final_time"], at))
    folder = os.path.join(out, "undamped_plain")
    fresh(folder)
    status, output, command = run(program, undamped[:-1] + ["1.0"], folder)
    check(status == 0, "`%s`: exit %d; output:\n%s" % (command, status, output))
    check("warning" in output and "energy balance" in output and "mesh changes" in output,
          "no warnings on stderr:\n" + output)
    h = read_report(folder)["health"]
    check(not h["healthy"] and len(h["warnings"]) == 2 and h["mesh_change_rate"]["exceeded_at"] is not None,
          "run.json health %r" % h)
    print("undamped plain merge to 1 s: warned (energy at %g s, churn at %g s)" %
          (h["energy_balance"]["exceeded_at"], h["mesh_change_rate"]["exceeded_at"]))


def spatial(program, out):
    """falling_cable --dim 3 (docs/SPATIAL.md). S1: the paper's cable, adaptive with lowered thresholds so that it
    divides and merges within the run, in space and in the plane: the same mesh events, the same tip and
    energies; z = 0 everywhere. S3 (pinned, undamped, v_z = V s/L): out of the plane, with the energy
    conserved."""
    common = ["--mesh", "adaptive", "--elements", "6", "--phi-max", "0.05", "--phi-min", "0.02", "--t-end", "0.3",
              "--snapshots", "0.3", "--probes", "1.5,3", "--vtk-every", "0.1"]
    runs = {}
    for dim in (2, 3):
        folder = os.path.join(out, "s1_%dd" % dim)
        fresh(folder)
        status, text, command = run(program, common + ["--dim", str(dim)], folder)
        check(status == 0, command + " exited with %d: %s" % (status, text))
        runs[dim] = check_all_csv(folder, names=tuple(HEADERS))
        report = read_report(folder)
        check(report.get("dim", 2) == dim and ("dim" in report) == (dim == 3),
              folder + ': run.json "dim" is %r' % report.get("dim"))
    planar, spatial_run = runs[2], runs[3]
    check(len(planar["events.csv"]) > 0, "S1: no mesh change in 0.3 s: the check does not test adaptivity")
    # Tolerance: the 3D run solves the same equations with 6 x 6 blocks; with the motion in the plane its
    # z rows vanish exactly, and the planar rows differ only by the order of floating-point sums, which can
    # move the iterate where Newton stops within its tolerance (1.9e-12 m per step; hht_options). Positions:
    # 1e-9 m, the round-off standard of the spatial cable's tests, far below the 1e-3 m the tip moves per
    # step (measured 1.6e-10 m).
    # Velocities, energies and curvatures are derived from them: a position difference d that a step leaves
    # carries the velocity difference gamma / (beta h) d = 8e3 /s times it, 1.5e-8 m/s for d = 1.9e-12 m, and
    # with it 1.84 kg x 3 m/s x 1.5e-8 m/s = 8e-8 J of kinetic energy; a position difference of 1e-10 m over
    # the shortest element's 0.0625 m is 2.6e-8 /m of curvature. So 1e-7 for those (relative to
    # max(1, |value|); measured 2.3e-9 m/s, 1.3e-9 J, 1.9e-9 /m).
    positions = ("t", "elements", "tip_x", "tip_y", "element", "x0", "x1", "length", "s", "x", "y", "node")
    for name, keys in (("history.csv", ("t", "elements", "tip_x", "tip_y", "tip_vx", "tip_vy", "kinetic", "strain",
                                        "gravity", "dissipated", "total")),
                       ("events.csv", ("t", "element", "x0", "x1", "length")),
                       ("probes.csv", ("t", "s", "x", "y")), ("snapshots.csv", ("t", "node", "s", "x", "y")),
                       ("shape.csv", ("t", "s", "x", "y")), ("curvature.csv", ("t", "s"))):
        a, b = planar[name], spatial_run[name]
        check(len(a) == len(b), "S1 %s: %d rows in the plane, %d in space" % (name, len(a), len(b)))
        for row_a, row_b in zip(a, b):
            for key in keys:
                tolerance = 1e-9 if key in positions else 1e-7
                check(abs(row_a[key] - row_b[key]) <= tolerance * max(1.0, abs(row_a[key])),
                      "S1 %s: %s = %r in the plane, %r in space" % (name, key, row_a[key], row_b[key]))
            for key in ("tip_z", "tip_vz", "z"):
                if key in row_b:
                    check(row_b[key] == 0, "S1 %s: %s = %r, not 0" % (name, key, row_b[key]))
        if name == "curvature.csv":  # |kappa| in space, the signed curvature in the plane
            for row_a, row_b in zip(a, b):
                check(abs(abs(row_a["curvature"]) - row_b["curvature"]) <= 1e-7 * max(1.0, abs(row_a["curvature"])),
                      "S1 curvature.csv: %r in the plane, |kappa| = %r in space" % (row_a["curvature"],
                                                                                   row_b["curvature"]))
    with open(os.path.join(out, "s1_3d", "vtk", "cable_0000.vtp")) as f:
        check(" 0\n" in f.read(), "S1 VTK: the points have no z")
    # S3, undamped: the total energy stays within the planar program's standard (1e-3 of the peak kinetic
    # energy, what the 2D runs keep at this dt; measured 5e-6 over 3 s on 36 elements)
    folder = os.path.join(out, "s3")
    fresh(folder)
    status, text, command = run(program, ["--dim", "3", "--support", "pinned", "--damping", "0", "--elements", "6",
                                          "--initial-velocity-profile", "linear", "--initial-velocity", "1",
                                          "--t-end", "0.5", "--snapshots", "0.5"], folder)
    check(status == 0, command + " exited with %d: %s" % (status, text))
    history = check_all_csv(folder)["history.csv"]
    check(abs(history[0]["tip_vz"] - 1) < 1e-12, "S3: initial tip v_z %r, expected V = 1 m/s" % history[0]["tip_vz"])
    check(max(abs(r["tip_z"]) for r in history) > 0.1, "S3: the tip stays in the plane")
    peak = max(r["kinetic"] for r in history)
    drift = max(abs(r["total"] - history[0]["total"]) for r in history)
    check(drift <= 1e-3 * peak, "S3: total energy drifts by %g J, peak kinetic %g J" % (drift, peak))
    print("S1: %d rows and %d mesh events equal in the plane and in space; S3: energy drift %.3g of the peak "
          "kinetic energy" % (len(planar["history.csv"]), len(planar["events.csv"]), drift / peak))


def main():
    if len(sys.argv) < 4:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    command, program, out = sys.argv[1:4]
    if command == "interrupt":
        interrupt(program, out, sys.argv[4])
    elif command == "full-disk":
        full_disk(program, out)
    elif command == "existing":
        existing(program, out)
    elif command == "probes":
        probes(program, out)
    elif command == "health":
        health(program, out)
    elif command == "spatial":
        spatial(program, out)
    elif command == "taut-pulse":
        taut_pulse(program, out)
    else:
        fail("unknown check " + command)


if __name__ == "__main__":
    main()
