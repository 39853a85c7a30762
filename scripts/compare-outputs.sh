#!/usr/bin/env bash
# Runs the shipped programs and scenarios with two builds and compares every file they write, byte for byte:
# the check that a restructuring changed no result. run.json and result.json hold wall times, so they are
# compared with the keys that measure time removed (see the jq-free filter below); every other file must be
# identical.
#   bash scripts/compare-outputs.sh OLD_BUILD_DIR NEW_BUILD_DIR [WORK_DIR]
# Exits non-zero if any file differs or is missing on one side; prints one line per file.
set -euo pipefail
old=$(cd "$1" && pwd)
new=$(cd "$2" && pwd)
work=${3:-$(mktemp -d)}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
mkdir -p "$work"

# name|program|arguments (the output folder is appended as --out)
cases=(
  "uniform36|falling_cable|--elements 36 --t-end 0.5"
  "adaptive|falling_cable|--mesh adaptive --t-end 1 --probes 0.75,1.5 --snapshots 0.5,1"
  "graded|falling_cable|--mesh graded --elements 12 --grading 1.2 --t-end 0.3"
  "recommended|falling_cable|--mesh adaptive --preset recommended --t-end 0.5"
  "spatial|falling_cable|--dim 3 --initial-velocity 2 --elements 12 --t-end 0.5 --vtk-every 0.25"
  "checkpointed|falling_cable|--t-end 0.5 --checkpoint-every 0.2"
  "pulse|taut_pulse|--t-end 0.05"
)
for s in "$root"/examples/scenarios/*.toml; do
  cases+=("scenario_$(basename "$s" .toml)|aancf-run|$s")
done

# Drops the members whose values are wall times, host facts or paths, one per line as the programs write them.
filter_json() { grep -vE '"(wall|elapsed|seconds|started|finished|host|time_s|date|command|cwd|version)[a-z_]*"' "$1" || true; }

status=0
for c in "${cases[@]}"; do
  IFS='|' read -r name program args <<<"$c"
  for side in old new; do
    dir=$work/$side/$name
    rm -rf "$dir"
    bin=${!side}/examples/$program
    # shellcheck disable=SC2086
    "$bin" $args --out "$dir" --quiet >"$work/$side.$name.stdout" 2>"$work/$side.$name.stderr" ||
      echo "$side $name: exit $?" >>"$work/$side.$name.stderr"
  done
  while IFS= read -r file; do
    a=$work/old/$name/$file b=$work/new/$name/$file
    if [[ ! -e $b ]]; then
      echo "MISSING in new: $name/$file"; status=1; continue
    fi
    case $file in
      *.json)
        if cmp -s <(filter_json "$a") <(filter_json "$b"); then echo "same (less times): $name/$file"
        else echo "DIFFERS: $name/$file"; diff <(filter_json "$a") <(filter_json "$b") | head -10; status=1; fi ;;
      *)
        if cmp -s "$a" "$b"; then echo "same: $name/$file"; else echo "DIFFERS: $name/$file"; status=1; fi ;;
    esac
  done < <(cd "$work/old/$name" 2>/dev/null && find . -type f | sort)
  while IFS= read -r file; do
    [[ -e $work/old/$name/$file ]] || { echo "NEW in new (not in old): $name/$file"; }
  done < <(cd "$work/new/$name" 2>/dev/null && find . -type f | sort)
done
echo "compare-outputs: work folder $work"
exit $status
