#!/usr/bin/env bash
# Checks the formatting, builds the library checks, tests, example programs and the Python module in Release, runs
# the test suite (ctest), then installs the Python package into a virtual environment under the build folder and runs
# its tests (pytest). Exits non-zero on any failure. The benchmark programs (bench/) are not tests: they are left out
# unless asked for.
#   AANCF_BUILD_DIR          build directory (default: build)
#   AANCF_BUILD_BENCHMARKS   ON also builds the benchmark programs (default: OFF, which keeps CI short:
#                            they are about a third of the compile time)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir=${AANCF_BUILD_DIR:-build}
benchmarks=${AANCF_BUILD_BENCHMARKS:-OFF}

bash scripts/install-deps.sh
bash scripts/check-format.sh          # the tree is formatted as .clang-format says
# the Python package's build tools (nanobind, scikit-build-core) from PyPI into a virtual environment
mkdir -p "$build_dir"
venv=$(cd "$build_dir" && pwd)/python-venv
[[ -x $venv/bin/python ]] || python3 -m venv "$venv"
"$venv/bin/python" -m pip install -q "nanobind>=2.4" "scikit-build-core>=0.10"
# one build folder for the C++ tests and the module: the package install below finds it built
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DAANCF_BUILD_BENCHMARKS="$benchmarks" \
  -DAANCF_BUILD_PYTHON=ON "-DPython_EXECUTABLE=$venv/bin/python"
cmake --build "$build_dir" -j 2
ctest --test-dir "$build_dir" -j2 --output-on-failure --no-tests=error
# the package (pip install . with the same build folder and options: nothing is left to compile) and its tests;
# pytest's exit status 5 (no tests collected) fails the script as any other
CMAKE_GENERATOR=Ninja "$venv/bin/python" -m pip install -q --no-build-isolation \
  -C "build-dir=$(cd "$build_dir" && pwd)" -C cmake.define.AANCF_BUILD_TESTS=ON \
  -C "cmake.define.AANCF_BUILD_BENCHMARKS=$benchmarks" ".[test]"
AANCF_RUN="$(cd "$build_dir" && pwd)/examples/aancf-run" "$venv/bin/python" -m pytest python/tests -p no:cacheprovider
