#!/usr/bin/env bash
# Builds everything (library checks, tests, examples, benchmarks) in Release
# and runs the test suite. Exits non-zero on any failure.
#   AANCF_BUILD_DIR   build directory (default: build)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir=${AANCF_BUILD_DIR:-build}

bash scripts/install-deps.sh
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build_dir" -j 2
ctest --test-dir "$build_dir" -j2 --output-on-failure --no-tests=error
