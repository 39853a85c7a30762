"""aancf-sweep: a parameter sweep of a scenario from the command line (aancf.sweep)."""
import argparse
import sys

from ._errors import ScenarioError
from .sweep import cases_of_grid, sweep


def parse_value(text):
    """A command-line value as the TOML value it spells: 12 -> int, 1e-3 -> float, true -> bool, else a string."""
    lowered = text.strip().lower()
    if lowered in ("true", "false"):
        return lowered == "true"
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def parse_vary(items):
    grid = {}
    for item in items:
        key, sep, values = item.partition("=")
        if not sep or not key or not values:
            raise argparse.ArgumentTypeError(f"--vary {item}: must be KEY=V1,V2,... (e.g. cable.elements=12,24,48)")
        grid[key.strip()] = [parse_value(v) for v in values.split(",")]
    return grid


def main(argv=None):
    parser = argparse.ArgumentParser(prog="aancf-sweep", description="Runs a scenario over a grid of overrides on "
                                     "Dask (a LocalCluster unless --scheduler) into a store of results.")
    parser.add_argument("scenario", help="the scenario file (TOML, docs/SCENARIOS.md)")
    parser.add_argument("--vary", action="append", default=[], metavar="KEY=V1,V2,...",
                        help="a key and its values; several --vary make every combination")
    parser.add_argument("--store", required=True, help="the store folder (finished cases are skipped)")
    parser.add_argument("--scheduler", default=None, help="a Dask scheduler address, e.g. tcp://host:8786")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    try:
        grid = parse_vary(args.vary)
    except argparse.ArgumentTypeError as error:
        parser.error(str(error))
    if not grid:
        parser.error("give at least one --vary KEY=V1,V2,...")
    try:
        result = sweep(args.scenario, cases=cases_of_grid(grid), store=args.store, client=args.scheduler,
                       progress=not args.no_progress)
    except ScenarioError as error:
        print(f"aancf-sweep: {error}", file=sys.stderr)
        return 2
    failed = len(result.failed)
    print(f"aancf-sweep: {len(result.records)} cases, {failed} not completed; summary in {result.store}/summary.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())
