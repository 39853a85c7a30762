#!/usr/bin/env bash
# The paper's falling-cable study: builds the falling_cable example, runs each
# case into out/<case>/, then plots them if scripts/plot_study.py exists.
#   AANCF_BUILD_DIR   build directory (default: build)
#   AANCF_OUT_DIR     output directory (default: out)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir=${AANCF_BUILD_DIR:-build}
out_dir=${AANCF_OUT_DIR:-out}
falling_cable="$build_dir/examples/falling_cable"

bash scripts/install-deps.sh
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release
if ! cmake --build "$build_dir" --target falling_cable -j 2; then
  echo "run-study.sh: could not build the target falling_cable" \
       "(it is defined in examples/CMakeLists.txt)" >&2
  exit 1
fi
if [[ ! -x $falling_cable ]]; then
  echo "run-study.sh: $falling_cable was not built" >&2
  exit 1
fi

# run_case NAME [ARGS...]: runs falling_cable --out $out_dir/NAME ARGS...
run_case() {
  local name=$1
  shift
  echo "== run-study.sh: case $name: falling_cable --out $out_dir/$name $*"
  mkdir -p "$out_dir/$name"
  "$falling_cable" --out "$out_dir/$name" "$@"
}

# --- The study: one run_case line per case -----------------------------------
# The paper's sect. 8 (THEORY.md section 5): uniform meshes for the convergence study and the
# reference, then the adaptive mesh with the plain and the continuity-optimised merge.
run_case uniform6 --mesh uniform --elements 6
run_case uniform12 --mesh uniform --elements 12
run_case uniform24 --mesh uniform --elements 24
run_case uniform36 --mesh uniform --elements 36
run_case uniform72 --mesh uniform --elements 72
run_case adaptive_plain --mesh adaptive --elements 6 --merge plain
run_case adaptive_continuity --mesh adaptive --elements 6 --merge continuity

# --- Plots -------------------------------------------------------------------
if [[ -f scripts/plot_study.py ]]; then
  # Debian's python3 has matplotlib; a python3 earlier on PATH may not.
  /usr/bin/python3 scripts/plot_study.py "$out_dir"
  echo "run-study.sh: data and figures are in $out_dir/:"
  find "$out_dir" -maxdepth 2 \( -name '*.png' -o -name '*.pdf' -o -name '*.svg' \) | sort
else
  echo "run-study.sh: data is in $out_dir/ (no scripts/plot_study.py yet, so no figures)"
fi
