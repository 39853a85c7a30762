#!/usr/bin/env python3
"""Checks of checkpoints and restarts (docs/CHECKPOINT.md) that a CMake script cannot make.

    checkpoint_checks.py restart PROGRAM OUT CASE [OPTIONS...]   0 -> T in one go equals 0 -> T/2, checkpoint,
                                                                restart, T/2 -> T: every output file byte for
                                                                byte, and the final state bit for bit
    checkpoint_checks.py interrupt PROGRAM OUT                   SIGINT mid-run: valid files, run.json
                                                                "interrupted" naming the checkpoint, and the
                                                                restart from it equals an uninterrupted run
    checkpoint_checks.py refusals PROGRAM OTHER_PROGRAM OUT      corrupt, truncated, wrong-version, foreign and
                                                                mismatched checkpoints: exit 2, a clear message,
                                                                no output folder

The checkpoint is decoded here by an independent reader of the documented format (its CRC-32 by Python's
zlib), so the format's description is checked too. Python's standard library only.
"""
import json
import os
import shutil
import signal
import struct
import subprocess
import sys
import time
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from program_checks import check, check_all_csv, fail, fresh, read_report, run  # noqa: E402

OUTPUTS = ("history.csv", "events.csv", "snapshots.csv", "curvature.csv", "shape.csv", "probes.csv")


class Payload:
    """A reader of the payload fields in the order of docs/CHECKPOINT.md."""

    def __init__(self, data):
        self.data, self.at = data, 0

    def take(self, n):
        check(self.at + n <= len(self.data), "the checkpoint payload ends early")
        chunk = self.data[self.at:self.at + n]
        self.at += n
        return chunk

    def u64(self):
        return struct.unpack("<Q", self.take(8))[0]

    def u32(self):
        return struct.unpack("<I", self.take(4))[0]

    def f64(self):
        return struct.unpack("<d", self.take(8))[0]

    def boolean(self):
        return self.take(1)[0] == 1

    def string(self):
        return self.take(self.u64()).decode("utf-8", "replace")

    def doubles(self):
        n = self.u64()
        return list(struct.unpack("<%dd" % n, self.take(8 * n)))


def read_checkpoint(path):
    """The checkpoint's header checked, and its payload's fields up to the model's state, plus the raw bytes
    of everything from the mesh on (the state that decides the rest of the run)."""
    with open(path, "rb") as f:
        data = f.read()
    check(data[:8] == b"AANCFCKP", path + ": no magic")
    version, length, crc = struct.unpack("<IQI", data[8:24])
    check(version == 4, path + ": format version %d" % version)
    payload = data[24:]
    check(len(payload) == length, path + ": payload length %d, header says %d" % (len(payload), length))
    check(zlib.crc32(payload) == crc, path + ": the CRC-32 of the payload does not match its header")
    p = Payload(payload)
    c = {"program": p.string(), "aancf_version": p.string()}
    c["command_lines"] = [[p.string() for _ in range(p.u64())] for _ in range(p.u64())]
    c["parameters"] = json.loads(p.string())
    c["last_recorded_time"], c["next_vtk_time"] = p.f64(), p.f64()
    c["vtk_times"] = p.doubles()
    c["files"] = {}
    for _ in range(p.u64()):
        name = p.string()
        c["files"][name] = (p.u64(), p.u32())
    c["mesh_changes"] = p.u64()
    c["integration_time"] = p.f64()
    c["model_state"] = payload[p.at:]  # mesh, state, stepper, simulation, support work, health, mesh hook
    nodes = p.u64()
    c["nodes"] = [(p.u64(), p.f64()) for _ in range(nodes)]
    c["next_node_id"], c["topology_version"] = p.u64(), p.u64()
    c["t"] = p.f64()
    c["q"] = p.doubles()
    return c


def compare_outputs(reference, other, names=OUTPUTS):
    for name in names:
        a, b = os.path.join(reference, name), os.path.join(other, name)
        if not os.path.exists(a):
            check(not os.path.exists(b), "%s exists, %s does not" % (b, a))
            continue
        with open(a, "rb") as f, open(b, "rb") as g:
            x, y = f.read(), g.read()
        if x != y:
            at = next((k for k in range(min(len(x), len(y))) if x[k] != y[k]), min(len(x), len(y)))
            line = x[:at].count(b"\n") + 1
            fail("%s differs from %s from byte %d (line %d): %r against %r" %
                 (b, a, at, line, x[at - 40:at + 40], y[at - 40:at + 40]))
    return sum(os.path.getsize(os.path.join(reference, n)) for n in names if os.path.exists(os.path.join(reference, n)))


def compare_runs(reference, restarted):
    """Every output file byte for byte (the VTK frames too), the counters, and the final checkpoints' model
    state bit for bit."""
    size = compare_outputs(reference, restarted)
    frames = os.path.join(reference, "vtk")
    if os.path.isdir(frames):
        names = sorted(os.listdir(frames))
        check(names == sorted(os.listdir(os.path.join(restarted, "vtk"))), "the VTK frames differ: " + str(names))
        size += compare_outputs(frames, os.path.join(restarted, "vtk"), names)
    a, b = read_report(reference), read_report(restarted)
    for r, out in ((a, reference), (b, restarted)):
        check(r["status"] == "completed", "%s/run.json says %r" % (out, r["status"]))
    check(a["counters"] == b["counters"], "counters differ: %r against %r" % (a["counters"], b["counters"]))
    check(a["mesh_changes"] == b["mesh_changes"] and a["final_elements"] == b["final_elements"],
          "mesh changes or final elements differ")
    check("restarted_from" in b and "restarted_from" not in a, "run.json restarted_from")
    ca = read_checkpoint(os.path.join(reference, a["checkpoint"]))
    cb = read_checkpoint(os.path.join(restarted, b["checkpoint"]))
    check(ca["t"] == cb["t"] == a["final_time"], "the final checkpoints are at %r and %r" % (ca["t"], cb["t"]))
    check(ca["model_state"] == cb["model_state"],
          "the final state (mesh, q, q_dot, q_dd, lambda, stepper, energies, monitors, policies) differs")
    check(ca["files"] == cb["files"] and ca["mesh_changes"] == cb["mesh_changes"], "output positions differ")
    return size, len(ca["model_state"]), a


def restart(program, out, case, options):
    """0 -> T against 0 -> T/2 with a checkpoint at T/2 and a restart to T (T = 0.2 s: 800 steps)."""
    fresh(out)
    os.makedirs(out)
    t_end, half = "0.2", "0.1"
    snapshots = ["--snapshots", "0.05,0.1,0.15,0.2"]
    full, first, second = (os.path.join(out, n) for n in ("full", "first", "restarted"))
    status, output, command = run(program, options + ["--t-end", t_end, "--checkpoint-every", t_end] + snapshots, full)
    check(status == 0, "`%s`: exit %d\n%s" % (command, status, output))
    status, output, command = run(program, options + ["--t-end", half, "--checkpoint-every", half,
                                                      "--snapshots", "0.05,0.1"], first)
    check(status == 0, "`%s`: exit %d\n%s" % (command, status, output))
    report = read_report(first)
    check(report["checkpoint"] == "checkpoint.bin" and report["checkpoint_time"] == 0.1, "run.json names no checkpoint")
    status, output, command = run(program, ["--restart", os.path.join(first, "checkpoint.bin"), "--t-end", t_end,
                                            "--checkpoint-every", t_end] + snapshots, second)
    check(status == 0, "`%s`: exit %d\n%s" % (command, status, output))
    size, state_bytes, a = compare_runs(full, second)
    check_all_csv(second)
    elements = a["final_elements"]
    print("%s: %d bytes of output identical, final state (%d bytes, %d elements, %d mesh changes) bit for bit; "
          "checkpoint %d bytes, written in %.2g ms" %
          (case, size, state_bytes, elements, a["mesh_changes"], os.path.getsize(os.path.join(second, "checkpoint.bin")),
           1e3 * a["checkpoints"]["wall_time_s"]))


def interrupt(program, out):
    """SIGINT mid-run (an adaptive run, after its first mesh changes): exit 130, valid files, run.json
    "interrupted" naming the checkpoint; the restart from it to T equals the uninterrupted 0 -> T."""
    fresh(out)
    os.makedirs(out)
    stopped, restarted, full = (os.path.join(out, n) for n in ("interrupted", "restarted", "full"))
    options = ["--mesh", "adaptive", "--elements", "6", "--output-every", "0.01", "--snapshots", "0.1,0.3"]
    process = subprocess.Popen([program] + options + ["--t-end", "100", "--out", stopped], stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True)
    history = os.path.join(stopped, "history.csv")
    deadline, rows = time.time() + 120, 0
    while time.time() < deadline and process.poll() is None:
        if os.path.exists(history):
            with open(history) as f:
                rows = sum(1 for _ in f)
            if rows > 45:  # past 0.44 s: the first divide of the benchmark is at 0.37 s
                break
        time.sleep(0.02)
    check(process.poll() is None, "the run ended before it could be interrupted")
    process.send_signal(signal.SIGINT)
    output, _ = process.communicate(timeout=120)
    check(process.returncode == 128 + signal.SIGINT, "exit status %d after SIGINT; output:\n%s" %
          (process.returncode, output))
    report = read_report(stopped)
    check(report["status"] == "interrupted", "run.json says %r" % report["status"])
    check(report.get("checkpoint") == "checkpoint.bin", "run.json of the interrupted run names no checkpoint")
    check_all_csv(stopped)
    c = read_checkpoint(os.path.join(stopped, "checkpoint.bin"))
    t = c["t"]
    check(t == report["final_time"], "the checkpoint is at %r, run.json says %r" % (t, report["final_time"]))
    for name, (length, crc) in c["files"].items():
        with open(os.path.join(stopped, name), "rb") as f:
            data = f.read()
        check(len(data) == length and zlib.crc32(data) == crc, name + " does not match the checkpoint's mark")
    # continue to 0.05 s past the next output time after the interruption, and compare with one run to there
    t_end = "%.2f" % (int(t * 100 + 1e-9) / 100 + 0.06)
    status, output, command = run(program, ["--restart", os.path.join(stopped, "checkpoint.bin"), "--t-end", t_end,
                                            "--checkpoint-every", "1000"], restarted)
    check(status == 0, "`%s`: exit %d\n%s" % (command, status, output))
    status, output, command = run(program, options + ["--t-end", t_end, "--checkpoint-every", "1000"], full)
    check(status == 0, "`%s`: exit %d\n%s" % (command, status, output))
    size, state_bytes, a = compare_runs(full, restarted)
    print("SIGINT at t = %.6f s (%d mesh changes by then): the restart to %s s equals the uninterrupted run "
          "(%d bytes of output, %d mesh changes, final state bit for bit)" %
          (t, c["mesh_changes"], t_end, size, a["mesh_changes"]))


def refusals(program, other_program, out):
    fresh(out)
    os.makedirs(out)
    source = os.path.join(out, "source")
    status, output, command = run(program, ["--t-end", "0.05", "--checkpoint-every", "0.05"], source)
    check(status == 0, "`%s`: exit %d\n%s" % (command, status, output))
    good = os.path.join(source, "checkpoint.bin")
    with open(good, "rb") as f:
        data = f.read()

    def variant(name, content):
        path = os.path.join(out, name)
        with open(path, "wb") as f:
            f.write(content)
        return path

    flipped = bytearray(data)
    flipped[len(data) // 2] ^= 0x10
    version = bytearray(data)
    version[8:12] = struct.pack("<I", 3)
    cases = [
        ("corrupt (a flipped byte)", [program, "--restart", variant("flipped.bin", bytes(flipped))],
         ["corrupt", "checksum"]),
        ("truncated", [program, "--restart", variant("truncated.bin", data[:len(data) - 100])], ["truncated"]),
        ("truncated header", [program, "--restart", variant("header.bin", data[:16])], ["truncated"]),
        ("wrong version", [program, "--restart", variant("version.bin", bytes(version))], ["format version 3"]),
        ("not a checkpoint", [program, "--restart", variant("text.bin", b"t,x\n0,1\n")], ["not an aancf checkpoint"]),
        ("missing", [program, "--restart", os.path.join(out, "none.bin")], ["cannot be read"]),
        ("another option", [program, "--restart", good, "--t-end", "0.1", "--dt", "1e-4"], ["--dt", "differs"]),
        ("another model option", [program, "--restart", good, "--t-end", "0.1", "--support", "pinned"],
         ["--support", "differs"]),
        ("another mesh option", [program, "--restart", good, "--t-end", "0.1", "--mesh", "adaptive"], ["--mesh"]),
        ("another dimension", [program, "--restart", good, "--t-end", "0.1", "--dim", "3"], ["--dim 3 differs"]),
        ("t-end before the checkpoint", [program, "--restart", good, "--t-end", "0.04"], ["--t-end", "0.05"]),
        ("into its own folder", [program, "--restart", good, "--t-end", "0.1", "--out", source], ["--out", "new folder"]),
        ("another program", [other_program, "--restart", good, "--t-end", "0.1"], ["a checkpoint of"]),
    ]
    # the rows up to the checkpoint are copied from beside it: a changed history.csv is refused too
    edited = os.path.join(out, "edited")
    shutil.copytree(source, edited)
    with open(os.path.join(edited, "history.csv"), "r+b") as f:
        f.seek(100)
        f.write(b"9")
    cases.append(("its outputs changed", [program, "--restart", os.path.join(edited, "checkpoint.bin"),
                                          "--t-end", "0.1"], ["history.csv", "changed"]))
    for k, (what, command, words) in enumerate(cases):
        target = os.path.join(out, "refused_%d" % k)
        if "--out" not in command:
            command = command + ["--out", target]
        result = subprocess.run(command, capture_output=True, text=True, timeout=120)
        message = (result.stdout + result.stderr).strip()
        check(result.returncode == 2, "%s: exit %d, expected 2: %s" % (what, result.returncode, message))
        for word in words:
            check(word in message, "%s: the message does not say %r: %s" % (what, word, message))
        check(not os.path.exists(target), "%s: the refused restart created %s" % (what, target))
        print("%s: exit 2, %s" % (what, message))


if __name__ == "__main__":
    mode = sys.argv[1] if len(sys.argv) > 1 else ""
    if mode == "restart" and len(sys.argv) >= 5:
        restart(sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5:])
    elif mode == "interrupt" and len(sys.argv) == 4:
        interrupt(sys.argv[2], sys.argv[3])
    elif mode == "refusals" and len(sys.argv) == 5:
        refusals(sys.argv[2], sys.argv[3], sys.argv[4])
    else:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
