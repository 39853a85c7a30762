#!/usr/bin/env bash
# Checks the formatting, builds the library checks, tests and example programs in Release and runs the test
# suite. Exits non-zero on any failure. The benchmark programs (bench/) are not tests: they are left out unless asked for.
#   AANCF_BUILD_DIR          build directory (default: build)
#   AANCF_BUILD_BENCHMARKS   ON also builds the benchmark programs (default: OFF, which keeps CI short:
#                            they are about a third of the compile time)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir=${AANCF_BUILD_DIR:-build}

bash scripts/install-deps.sh
bash scripts/check-format.sh          # the tree is formatted as .clang-format says
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DAANCF_BUILD_BENCHMARKS="${AANCF_BUILD_BENCHMARKS:-OFF}"
cmake --build "$build_dir" -j 2
ctest --test-dir "$build_dir" -j2 --output-on-failure --no-tests=error
