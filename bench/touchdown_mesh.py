#!/usr/bin/env python3
"""Accuracy per cost of the mesh that follows the touchdown point (docs/RESULTS.md, "A mesh that follows the
touchdown point"): examples/scenarios/mooring_line_bending.toml on its adaptive mesh at three tolerances, on
uniform meshes and on fixed graded meshes fine over the zone the touchdown point sweeps, all at the scenario's
dt. The accuracy is the largest bending moment of the run (envelope.csv, bending_moment_max) against a reference
(the finest uniform mesh at dt/2, or --reference-moment). Wall times are aancf-run's own (result.json: the
integration and the whole run, outputs included), the median over --rounds rounds that run the timed variants
in turn, so that their ratios are measured side by side.

    python3 bench/touchdown_mesh.py build/examples/aancf-run out/touchdown_mesh [--rounds 3] [--reference 5120]

Runs of the accuracy table already in the output folder (same scenario text, completed) are read, not run again.
Left out: nothing of what aancf-run does (reading, statics, outputs are in the whole run's time); the accuracy
of the other outputs (only the peak moment is compared).
"""
import argparse
import json
import pathlib
import re
import statistics
import subprocess

SCENARIO = pathlib.Path(__file__).resolve().parent.parent / "examples" / "scenarios" / "mooring_line_bending.toml"
COARSE = 42.5  # m, the scenario's initial (and coarsest) element


def graded_nodes(fine, a=290.0, b=425.0, length=850.0):
    """Elements of `fine` m over [a, b] (the touchdown point's sweep), COARSE elsewhere, halving in between."""
    levels, h = [], COARSE / 2
    while h > 1.01 * fine:
        levels.append(h)
        h /= 2
    left, right = a - sum(levels), b + sum(levels)
    n_left = max(1, round(left / COARSE))
    nodes = [i * left / n_left for i in range(n_left + 1)]
    for h in levels:
        nodes.append(nodes[-1] + h)
    n_fine = round((b - a) / fine)
    nodes += [a + i * (b - a) / n_fine for i in range(1, n_fine + 1)]
    for h in reversed(levels):
        nodes.append(nodes[-1] + h)
    n_right = max(1, round((length - right) / COARSE))
    nodes += [right + i * (length - right) / n_right for i in range(1, n_right + 1)]
    nodes[-1] = length
    return nodes


def variant(text, elements=None, nodes=None, adaptive=True, tolerance=None, dt=None):
    if not adaptive:
        text = text[: text.index("\n[adaptivity]\n") + 1] + text[text.index("\n[output]\n") + 1 :]
    if tolerance is not None:
        text = re.sub(r"(?m)^tolerance = .*$", f"tolerance = {tolerance}", text)
    if elements is not None:
        text = re.sub(r"(?m)^elements = .*$", f"elements = {elements}", text)
    if nodes is not None:
        text = re.sub(r"(?m)^elements = .*$", "nodes = [" + ", ".join(repr(x) for x in nodes) + "]", text)
    if dt is not None:
        text = re.sub(r"(?m)^dt = .*$", f"dt = {dt}", text)
    return text


def run(program, out, tag, text, reuse=False):
    """Runs aancf-run on `text` into out/tag; with `reuse`, a completed earlier run of the same text is read."""
    out.mkdir(parents=True, exist_ok=True)
    scenario = out / f"{tag}.toml"
    folder = out / tag
    done = reuse and scenario.exists() and scenario.read_text() == text and (folder / "result.json").exists()
    if not done or json.loads((folder / "result.json").read_text())["status"] != "completed":
        scenario.write_text(text)
        subprocess.run([program, str(scenario), "--out", str(folder), "--quiet", "--overwrite"], check=True)
    result = json.loads((folder / "result.json").read_text())
    rows = (folder / "envelope.csv").read_text().split("\n")[1:]
    moment = max(float(r.split(",")[3]) for r in rows if r)
    counts = [int(r.split(",")[1]) for r in (folder / "history.csv").read_text().split("\n")[1:] if r]
    return {
        "moment": moment,
        "mean_elements": sum(counts) / len(counts),
        "max_elements": max(counts),
        "integration": result["wall_time_integration_s"],
        "whole": result["wall_time_s"],
        "steps": result["counters"]["steps"],
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("program")
    parser.add_argument("out")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--reference", type=int, default=5120, help="uniform elements of the reference, at dt/2")
    parser.add_argument("--reference-moment", type=float, help="skip the reference run: its peak moment [N m]")
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    text = SCENARIO.read_text()
    dt = float(re.search(r"(?m)^dt = ([0-9.e-]+)", text).group(1))

    variants = {f"adaptive TOL {tol}": variant(text, tolerance=tol) for tol in (1.0, 0.5, 0.25)}
    for n in (640, 960, 1280, 2560):
        variants[f"uniform {n}"] = variant(text, elements=n, adaptive=False)
    for k in (32, 40, 64):
        nodes = graded_nodes(COARSE / k)
        variants[f"graded {COARSE / k:.3g} m ({len(nodes) - 1})"] = variant(text, nodes=nodes, adaptive=False)
    timed = ["adaptive TOL 0.5", "uniform 1280", next(n for n in variants if n.startswith("graded 0.664"))]

    if args.reference_moment:
        reference = args.reference_moment
    else:
        tag = f"reference_{args.reference}"
        reference_text = variant(text, elements=args.reference, adaptive=False, dt=dt / 2)
        reference = run(args.program, out, tag, reference_text, reuse=True)["moment"]
    results = {name: run(args.program, out, re.sub(r"\W+", "_", name), t, reuse=True) for name, t in variants.items()}
    times = {name: [] for name in timed}
    for _ in range(args.rounds):
        for name in timed:
            r = run(args.program, out, "timed_" + re.sub(r"\W+", "_", name), variants[name])
            times[name].append((r["integration"], r["whole"]))

    print(f"reference (uniform {args.reference}, dt = {dt / 2} s): largest moment {reference:.1f} N m\n")
    print("| mesh | largest moment [N m] | error | elements mean (max) |")
    print("|---|---|---|---|")
    for name, r in results.items():
        print(f"| {name} | {r['moment']:.1f} | {100 * (r['moment'] / reference - 1):+.2f} % | "
              f"{r['mean_elements']:.0f} ({r['max_elements']}) |")
    base = statistics.median(w for w, _ in times[timed[0]])
    base_whole = statistics.median(w for _, w in times[timed[0]])
    print(f"\nwall time, median of {args.rounds} rounds in turn:\n")
    print("| mesh | integration [s] | whole run [s] | integration / adaptive | whole / adaptive |")
    print("|---|---|---|---|---|")
    for name in timed:
        integration = statistics.median(w for w, _ in times[name])
        whole = statistics.median(w for _, w in times[name])
        print(f"| {name} | {integration:.2f} | {whole:.2f} | {integration / base:.2f} | {whole / base_whole:.2f} |")


if __name__ == "__main__":
    main()
