#!/usr/bin/env python3
"""Checks that run.json, the messages and the progress display never say what did not happen.

    run_report_checks.py startup-failure FALLING_CABLE AANCF_RUN SCENARIO OUT
        a run that fails while it starts up: exit 1, run.json "failed" with the error (never "running");
        a diameter too small for a section: exit 2 and no folder, from both programs
    run_report_checks.py configuration-write AANCF_RUN SCENARIO OUT
        ulimit -f cuts configuration.csv: run.json and result.json both "failed" with the same error
    run_report_checks.py lock FALLING_CABLE OUT
        a second run into the folder of a run still going: exit 2 naming the folder, with or without
        --overwrite, and the first run's files untouched; once it ended, --overwrite replaces it
    run_report_checks.py folder-not-created FALLING_CABLE AANCF_RUN OUT
        an --out that cannot be created: exit 1, and no "partial output kept in" it
    run_report_checks.py signal-checkpoint AANCF_RUN FALLING_CABLE SCENARIO OUT
        aancf-run stopped by SIGINT writes no checkpoint (it cannot restart one); falling_cable refuses a
        checkpoint of aancf-run with the message of docs/CHECKPOINT.md
    run_report_checks.py progress FALLING_CABLE TAUT_PULSE AANCF_RUN SCENARIO OUT
        the progress line on a terminal (a pty) and never with --quiet or on a pipe; the files are the same

SCENARIO is examples/scenarios/falling_cable.toml (the tests write variants of it). Python's standard
library only. Exits non-zero with a message on the first failed check.
"""
import filecmp
import json
import os
import pty
import re
import resource
import select
import signal
import struct
import subprocess
import sys
import time
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from program_checks import check, fail, fresh  # noqa: E402 (beside this file)


def run(command, **kwargs):
    result = subprocess.run(command, capture_output=True, text=True, timeout=300, **kwargs)
    return result.returncode, result.stdout + result.stderr


def read_json(path):
    check(os.path.exists(path), "no " + path)
    with open(path) as f:
        return json.load(f)


def scenario_variant(scenario, out, name, replacements):
    """A copy of the scenario with lines replaced: {prefix of the line: new line}."""
    lines = []
    with open(scenario) as f:
        for line in f:
            for prefix, new in replacements.items():
                if line.startswith(prefix):
                    line = new + "\n"
            lines.append(line)
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, name + ".toml")
    with open(path, "w") as f:
        f.writelines(lines)
    return path


def startup_failure(falling_cable, aancf_run, scenario, out):
    fresh(out)
    os.makedirs(out)
    for option, value in (("--length", "1e-300"), ("--gravity", "1e308")):
        folder = os.path.join(out, "falling_cable" + option)
        code, text = run([falling_cable, option, value, "--t-end", "0.01", "--out", folder])
        check(code == 1, "falling_cable %s %s: exit %d, not 1: %s" % (option, value, code, text))
        report = read_json(os.path.join(folder, "run.json"))
        check(report["status"] == "failed" and report.get("error"),
              "falling_cable %s %s: run.json says %r with error %r" % (option, value, report["status"],
                                                                     report.get("error")))
        check(report["error"] in text, "the message does not give run.json's error: " + text)
    scenarios = os.path.join(out, "scenarios")
    for name, replacements in (("length", {"length =": "length = 1e-308"}),
                               ("gravity", {"gravity =": "gravity = [0, -1e308]"})):
        path = scenario_variant(scenario, scenarios, name, dict(replacements, **{"t_end =": "t_end = 0.01",
                                                                                 "snapshots =": ""}))
        folder = os.path.join(out, "aancf_run_" + name)
        code, text = run([aancf_run, path, "--out", folder])
        check(code == 1, "aancf-run with %s: exit %d, not 1: %s" % (name, code, text))
        for file in ("run.json", "result.json"):
            report = read_json(os.path.join(folder, file))
            check(report["status"] == "failed" and report.get("error"),
                  "aancf-run with %s: %s says %r with error %r" % (name, file, report["status"], report.get("error")))
    # "exit 2, nothing written" for a diameter whose section is 0 in double precision, in both programs
    folder = os.path.join(out, "falling_cable_diameter")
    code, text = run([falling_cable, "--diameter", "1e-200", "--t-end", "0.01", "--out", folder])
    check(code == 2 and "--diameter" in text, "falling_cable --diameter 1e-200: exit %d: %s" % (code, text))
    check(not os.path.exists(folder), "falling_cable --diameter 1e-200 created " + folder)
    path = scenario_variant(scenario, scenarios, "diameter", {"d =": "d = 1e-200"})
    folder = os.path.join(out, "aancf_run_diameter")
    code, text = run([aancf_run, path, "--out", folder])
    check(code == 2, "aancf-run with d = 1e-200: exit %d: %s" % (code, text))
    check(not os.path.exists(folder), "aancf-run with d = 1e-200 created " + folder)


def configuration_write(aancf_run, scenario, out):
    """configuration.csv of 40 elements x 16 samples at 17 digits is about 100 kB; the run's other files
    (two output times, no snapshots) are a few kB: a limit of 32 kB cuts configuration.csv alone."""
    fresh(out)
    path = scenario_variant(scenario, out + "_scenario", "configuration",
                            {"elements =": "elements = 40", "t_end =": "t_end = 0.01", "output_every =":
                             "output_every = 0.01", "snapshots =": ""})
    limit = 32 * 1024

    def limit_files():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    code, text = run([aancf_run, path, "--out", out], preexec_fn=limit_files)
    check(code == 1, "exit %d, not 1: %s" % (code, text))
    check("configuration.csv" in text, "the message does not name configuration.csv: " + text)
    report = read_json(os.path.join(out, "run.json"))
    result = read_json(os.path.join(out, "result.json"))
    check(result["status"] == "failed", "result.json says " + result["status"])
    check(report["status"] == "failed", "run.json says %r while result.json says failed" % report["status"])
    check(report.get("error") == result.get("error"), "run.json's error %r, result.json's %r" %
          (report.get("error"), result.get("error")))


def wait_for(path, seconds=60):
    deadline = time.time() + seconds
    while not os.path.exists(path):
        check(time.time() < deadline, "no " + path + " after %d s" % seconds)
        time.sleep(0.02)


def lock(falling_cable, out):
    fresh(out)
    # 300 s of 24 elements: about 10 s on a fast machine (it is interrupted long before), so that it still runs
    # when the second run starts (30 s of 12 elements took 0.3 s, the time this check waits)
    first = subprocess.Popen([falling_cable, "--elements", "24", "--t-end", "300", "--out", out],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_for(os.path.join(out, "history.csv"))
        time.sleep(0.3)
        for extra in ([], ["--overwrite"]):
            code, text = run([falling_cable, "--elements", "6", "--t-end", "0.01", "--out", out] + extra)
            check(code == 2, "a second run %s into the folder of a running one: exit %d: %s" % (extra, code, text))
            check(out in text and "still going" in text, "the message does not say the folder is in use: " + text)
            check(first.poll() is None, "the first run ended")
            report = read_json(os.path.join(out, "run.json"))
            check(report["status"] == "running" and report["parameters"]["t_end"] == 300,
                  "the second run touched the first one's run.json: " + json.dumps(report)[:200])
        first.send_signal(signal.SIGINT)
        _, err = first.communicate(timeout=120)
        check(first.returncode == 128 + signal.SIGINT, "the first run: exit %d: %s" % (first.returncode, err))
    finally:
        if first.poll() is None:
            first.kill()
            first.wait()
    code, text = run([falling_cable, "--elements", "6", "--t-end", "0.01", "--overwrite", "--out", out])
    check(code == 0, "--overwrite after the first run ended: exit %d: %s" % (code, text))
    check(read_json(os.path.join(out, "run.json"))["status"] == "completed", "the replacing run did not complete")


def folder_not_created(falling_cable, aancf_run, scenario, out):
    fresh(out)
    os.makedirs(out)
    blocker = os.path.join(out, "a_file")
    with open(blocker, "w") as f:
        f.write("not a folder\n")
    folder = os.path.join(blocker, "run")
    for command in ([falling_cable, "--t-end", "0.01", "--out", folder], [aancf_run, scenario, "--out", folder]):
        code, text = run(command)
        check(code == 1, "%s: exit %d, not 1: %s" % (command[0], code, text))
        check("partial output kept" not in text, "%s says partial output is kept in a folder it could not create: %s"
              % (command[0], text))
        check(folder in text, "%s: the message does not name the folder: %s" % (command[0], text))


def string_field(payload, at):
    (length,) = struct.unpack_from("<Q", payload, at)
    return payload[at + 8:at + 8 + length].decode(), at + 8 + length


def as_checkpoint_of(program, source, target):
    """The checkpoint `source` rewritten as `program` without command lines wrote it (as aancf-run did at a
    signal): program, version, no command lines, the rest of the payload as it was (docs/CHECKPOINT.md)."""
    with open(source, "rb") as f:
        data = f.read()
    payload = data[24:]
    _, at = string_field(payload, 0)
    version, at = string_field(payload, at)
    (lines,) = struct.unpack_from("<Q", payload, at)
    at += 8
    for _ in range(lines):
        (count,) = struct.unpack_from("<Q", payload, at)
        at += 8
        for _ in range(count):
            _, at = string_field(payload, at)
    encode = lambda text: struct.pack("<Q", len(text)) + text.encode()
    new = encode(program) + encode(version) + struct.pack("<Q", 0) + payload[at:]
    with open(target, "wb") as f:
        f.write(data[:12] + struct.pack("<Q", len(new)) + struct.pack("<I", zlib.crc32(new)) + new)


def signal_checkpoint(aancf_run, falling_cable, scenario, out):
    fresh(out)
    path = scenario_variant(scenario, out + "_scenario", "long", {"t_end =": "t_end = 30.0", "snapshots =":
                                                                  "", "elements =": "elements = 12"})
    process = subprocess.Popen([aancf_run, path, "--quiet", "--out", out], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    try:
        wait_for(os.path.join(out, "history.csv"))
        time.sleep(0.3)
        process.send_signal(signal.SIGINT)
        _, err = process.communicate(timeout=120)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    check(process.returncode == 128 + signal.SIGINT, "aancf-run: exit %d: %s" % (process.returncode, err))
    report = read_json(os.path.join(out, "run.json"))
    check(report["status"] == "interrupted", "run.json says " + report["status"])
    check(not os.path.exists(os.path.join(out, "checkpoint.bin")),
          "aancf-run wrote a checkpoint that no program can restart")
    check("checkpoint" not in report, "run.json names a checkpoint: " + str(report.get("checkpoint")))
    # falling_cable given a checkpoint of aancf-run (one of its earlier versions wrote them): the message
    # of docs/CHECKPOINT.md, "a checkpoint of aancf-run, not of falling_cable"
    own = out + "_falling_cable"
    fresh(own)
    code, text = run([falling_cable, "--elements", "6", "--t-end", "0.02", "--checkpoint-every", "0.01", "--out", own])
    check(code == 0, "falling_cable --checkpoint-every: exit %d: %s" % (code, text))
    foreign = os.path.join(own, "of_aancf_run.bin")
    as_checkpoint_of("aancf-run", os.path.join(own, "checkpoint.bin"), foreign)
    target = own + "_restart"
    fresh(target)
    code, text = run([falling_cable, "--restart", foreign, "--t-end", "0.03", "--out", target])
    check(code == 2, "falling_cable --restart <aancf-run's checkpoint>: exit %d: %s" % (code, text))
    check("a checkpoint of aancf-run, not of falling_cable" in text, "not the documented message: " + text)
    check(not os.path.exists(target), "the refused restart created " + target)


def on_terminal(command):
    """Runs command with stderr on a pty (stdout on a pipe); returns its exit status and what stderr got."""
    master, slave = pty.openpty()
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=slave, text=False)
    os.close(slave)
    got = b""
    while True:
        ready, _, _ = select.select([master], [], [], 0.1)
        if ready:
            try:
                chunk = os.read(master, 4096)
            except OSError:  # the pty closed
                chunk = b""
            if not chunk and process.poll() is not None:
                break
            got += chunk
        elif process.poll() is not None:
            break
    process.wait(timeout=300)
    os.close(master)
    return process.returncode, got.decode(errors="replace")


def compare_folders(a, b):
    for name in sorted(os.listdir(a)):
        if name in ("run.json", "result.json") or os.path.isdir(os.path.join(a, name)):
            continue
        check(filecmp.cmp(os.path.join(a, name), os.path.join(b, name), shallow=False),
              "%s differs between %s and %s" % (name, a, b))


def progress(falling_cable, taut_pulse, aancf_run, scenario, out):
    """Runs of 150 elements, 0.8 s of wall time or more (24000 steps of 35 us on a fast idle machine; 6000 steps
    were 0.2 s there): the line shows after 0.2 s."""
    fresh(out)
    os.makedirs(out)
    path = scenario_variant(scenario, out, "scenario", {"elements =": "elements = 150", "t_end =": "t_end = 6",
                                                        "snapshots =": ""})
    line = re.compile(r"\r  t = [0-9.e+-]+ / [0-9.e+-]+ s   [0-9]+ steps/s   [0-9]+ elements   [0-9]+ s left")
    for name, command in (("falling_cable", [falling_cable, "--elements", "150", "--t-end", "6"]),
                          ("taut_pulse", [taut_pulse, "--elements", "150", "--t-end", "0.8"]),
                          ("aancf_run", [aancf_run, path])):
        shown = os.path.join(out, name + "_terminal")
        code, text = on_terminal(command + ["--out", shown])
        check(code == 0, "%s on a terminal: exit %d: %s" % (name, code, text))
        shown_lines = list(line.finditer(text))
        check(shown_lines, "%s on a terminal shows no progress line: %r" % (name, text[:300]))
        check(text.find("\r" + " " * 90 + "\r", shown_lines[-1].end()) >= 0,
              "%s leaves its progress line on the terminal: %r" % (name, text[-200:]))
        quiet = os.path.join(out, name + "_quiet")
        code, text = on_terminal(command + ["--quiet", "--out", quiet])
        check(code == 0 and "steps/s" not in text, "%s --quiet on a terminal: exit %d: %r" % (name, code, text[:300]))
        piped = os.path.join(out, name + "_pipe")
        code, text = run(command + ["--out", piped])
        check(code == 0 and "steps/s" not in text, "%s on a pipe: exit %d: %r" % (name, code, text[:300]))
        compare_folders(piped, shown)
        compare_folders(piped, quiet)


def main():
    checks = {
        "startup-failure": (startup_failure, 4),
        "configuration-write": (configuration_write, 3),
        "lock": (lock, 2),
        "folder-not-created": (folder_not_created, 4),
        "signal-checkpoint": (signal_checkpoint, 4),
        "progress": (progress, 5),
    }
    if len(sys.argv) < 2 or sys.argv[1] not in checks or len(sys.argv) != 2 + checks[sys.argv[1]][1]:
        fail("usage: see the file comment")
    function, _ = checks[sys.argv[1]]
    function(*sys.argv[2:])


if __name__ == "__main__":
    main()
