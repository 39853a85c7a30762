#!/usr/bin/env bash
# Runs the shipped programs and scenarios with two builds and compares every file they write, byte for byte:
# the check that a restructuring changed no result. run.json and result.json hold wall times, so they are
# compared with the keys that measure time removed (filter_json below), and checkpoints, which hold the wall
# time so far, by their size and by a restart from each; every other file must be identical.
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
  "restarted|falling_cable|--restart @SIDE@/checkpointed/checkpoint.bin --t-end 0.8"
  "pulse|taut_pulse|--t-end 0.05"
)
for s in "$root"/examples/scenarios/*.toml; do
  cases+=("scenario_$(basename "$s" .toml)|aancf-run|$s")
done

# Drops the members whose values are wall times, host facts or paths, one per line as the programs write them.
# A restart's run.json names its checkpoint, which is on the side's own path.
filter_json() {
  grep -vE '"(wall_time|microseconds_per|elapsed|started|finished|host|date)[a-z_]*"' "$1" |
    sed -e "s|$work/old/|$work/SIDE/|g" -e "s|$work/new/|$work/SIDE/|g" || true
}
# The programs' closing line on stdout, less its wall time ("... in 0.10 s").
filter_stdout() { sed -E 's/ in [0-9.e+-]+ s/ in <time> s/g' "$1"; }

status=0
for c in "${cases[@]}"; do
  IFS='|' read -r name program args <<<"$c"
  for side in old new; do
    # both sides write into the same folder (run.json names it), which is then moved aside
    dir=$work/$side/$name run=$work/run/$name
    rm -rf "$dir" "$run"
    mkdir -p "$work/$side" "$work/run"
    bin=${!side}/examples/$program
    # shellcheck disable=SC2086
    "$bin" ${args//@SIDE@/$work/$side} --out "$run" >"$work/$side.$name.stdout" 2>"$work/$side.$name.stderr" ||
      echo "$side $name: exit $?" >>"$work/$side.$name.stderr"
    if [[ -e $run ]]; then mv "$run" "$dir"; fi
  done
  if ! cmp -s <(filter_stdout "$work/old.$name.stdout") <(filter_stdout "$work/new.$name.stdout"); then
    echo "DIFFERS: $name stdout (less wall times)"; status=1
  fi
  if ! cmp -s "$work/old.$name.stderr" "$work/new.$name.stderr"; then echo "DIFFERS: $name stderr"; status=1; fi
  while IFS= read -r file; do
    a=$work/old/$name/$file b=$work/new/$name/$file
    if [[ ! -e $b ]]; then
      echo "MISSING in new: $name/$file"; status=1; continue
    fi
    case $file in
      *checkpoint.bin)  # holds the wall time so far and a CRC over it: the restart case compares what it holds
        if [[ $(stat -c %s "$a") == $(stat -c %s "$b") ]]; then echo "same size (holds a wall time): $name/$file"
        else echo "DIFFERS in size: $name/$file"; status=1; fi ;;
      *.json)
        if cmp -s <(filter_json "$a") <(filter_json "$b"); then echo "same (less times): $name/$file"
        else echo "DIFFERS: $name/$file"; diff <(filter_json "$a") <(filter_json "$b") | head -10 || true; status=1; fi ;;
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
