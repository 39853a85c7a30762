#!/usr/bin/env bash
# Builds the tests and example programs with AddressSanitizer and UndefinedBehaviorSanitizer (plus
# -fsanitize=float-cast-overflow, which -fsanitize=undefined leaves out in GCC) in a second build folder,
# and runs the test suite there, except the tests that only rebuild, compile or plot (package_consumer,
# policy_check.*, plot.study.smoke). Any sanitizer report fails its test (-fno-sanitize-recover=all, halt_on_error).
# Called by .ci/run after scripts/build-and-test.sh.
#   AANCF_SANITIZE_BUILD_DIR   build folder (default: build-sanitize)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir=${AANCF_SANITIZE_BUILD_DIR:-build-sanitize}
flags="-fsanitize=address,undefined -fsanitize=float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer"

# Left out to keep CI short: test_spatial takes a sixth of the whole compile time (the 3D element's
# templates and the falling-cable model); its element code paths are those the planar tests run through.
skipped_tests="test_spatial"

bash scripts/install-deps.sh
# -O1 instead of -O2: with the sanitizers it compiles a third faster (measured: 142 s against 217 s for
# the programs' run loop) and still runs the numeric tests in seconds
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DAANCF_BUILD_BENCHMARKS=OFF \
  "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" \
  "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DNDEBUG" -DAANCF_OPTIMISE_FLAG=-O1 "-DAANCF_SKIP_TESTS=$skipped_tests"
cmake --build "$build_dir" -j 2
export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$build_dir" -j2 --output-on-failure --no-tests=error -E '^(package_consumer|plot\.study\.smoke|policy_check\..*)$'
