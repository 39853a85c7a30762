#!/usr/bin/env bash
# Builds the library's core tests, the parsers' fuzz replays and falling_cable (with its command-line
# tests) with AddressSanitizer and UndefinedBehaviorSanitizer (its checks of arithmetic and values, see flags
# below; plus -fsanitize=float-cast-overflow, which
# -fsanitize=undefined leaves out in GCC) in a second build folder, and runs them there. Any sanitizer
# report fails its test (-fno-sanitize-recover=all, halt_on_error). Called by .ci/run after
# scripts/build-and-test.sh, which builds and runs everything without sanitizers.
# The compiler is clang (Debian's clang and libclang-rt-14-dev, installed by install-deps.sh --clang), where the
# main build's is GCC: the same code then goes through a second compiler's front end and warnings, and clang's
# front end instantiates this code's templates in about half GCC's time (measured side by side on the sanitized
# files: adaptivity.test.cpp 102 s -> 60 s, the planar run loop 76 s -> 54 s; the whole sanitized build about a
# third shorter).
#   AANCF_SANITIZE_BUILD_DIR   build folder (default: build-sanitize)
#   AANCF_SANITIZE_CXX         the compiler (default: clang++, e.g. clang++-14; g++ works too)
#   AANCF_SANITIZE_ALL=1       build and run every test under the sanitizers (about twice the time)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir=${AANCF_SANITIZE_BUILD_DIR:-build-sanitize}
# UBSan without its four checks on every memory access (null, alignment, object-size, pointer-overflow): they
# doubled the compile time of the sanitized build (measured on the programs' run loop at -O1: 196 s with them,
# 101 s without, 98 s for ASan alone), and each is covered otherwise: a null or out-of-bounds access is an
# AddressSanitizer report (SEGV or redzone), and the code has no casts that could misalign (its only
# reinterpret_cast is char to zlib's unsigned char). The checks that remain are those of the arithmetic and of
# the values (signed overflow, shifts, division by zero, float-cast-overflow, bool and enum loads, array
# bounds, vla-bound, return, unreachable, vptr).
flags="-fsanitize=address,undefined -fno-sanitize=null,alignment,object-size,pointer-overflow -fsanitize=float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer"

# What runs sanitized, to keep CI short: the code that owns memory and reads outside input. The element,
# mesh, divide/merge and state transfer, chain and sparse solvers, HHT stepper, estimators and drivers
# (test_element, test_mesh, test_linear_solver, test_integrator, test_estimators, test_adaptivity), the winch's
# moving element and its mesh changes (test_winch); the
# readers of options, checkpoints and scenario files over their fuzz corpora; and the program layer (run
# loop in 2D and 3D, writers, signals, checkpoints) through falling_cable's command-line tests. Left out:
# the tests of the analyses, models, SUNDIALS, the spatial element and aancf-run's scenarios
# (test_analysis, test_model, test_sundials, test_spatial, test_scenarios) and the programs taut_pulse and
# aancf-run: measured, they are half of the sanitized compile time, and they run through the same
# containers and solvers as the tests above.
# test_loads (numerics of the load types, on the assembly the sanitized tests run) and test_option_table (the
# option tables, whose parsing the options' fuzz replay runs sanitized) are left out likewise
skipped_tests="test_spatial;test_analysis;test_model;test_sundials;test_scenarios;test_loads;test_option_table"
# the run loop for the default element type only (green, geometric; in 2D and 3D): the CLI tests use it, and
# the four types' instantiations differ only in the strain measures, which the unit tests run
program_elements=default
targets=(test_element test_mesh test_linear_solver test_integrator test_estimators test_adaptivity test_winch
         falling_cable fuzz_program_options_replay fuzz_checkpoint_replay fuzz_scenario_replay)
# the tests that only rebuild, compile or plot, and those of the programs not built
# the stepper's two 1e4-element cases (divergence, predictor choice) are numerics on code the other cases run
# sanitized; under ASan they took 39 s of CPU. The Newton-start and correction-norm case: 5 x 4000 steps of
# numerics, likewise. The run-report checks, aancf-run's command-line refusals, the installed programs' test and
# examples/minimal need programs this build leaves out (aancf-run, taut_pulse, minimal), and the theory check
# compiles nothing.
not_run='^(package_consumer|package_programs|plot\.study\.smoke|policy_check\..*|docs\..*|example\.minimal|cli\.run_report\..*|cli\.taut_pulse\..*|cli\.aancf-run\..*|cli\.falling_cable\.restart_refusals|test_integrator\.(a diverging Newton iteration.*|both predictor choices.*|every Newton start and correction norm.*))$'
if [[ "${AANCF_SANITIZE_ALL:-0}" == 1 ]]; then
  skipped_tests=""
  program_elements=all
  targets=(all)
  not_run='^(package_consumer|package_programs|plot\.study\.smoke|policy_check\..*|docs\..*)$'
fi

compiler=${AANCF_SANITIZE_CXX:-clang++}
if [[ $(basename "$compiler") == clang* ]]; then bash scripts/install-deps.sh --clang; else bash scripts/install-deps.sh; fi
# -O1 instead of -O2: with the sanitizers it compiles a third faster (measured: 142 s against 217 s for
# the programs' run loop) and still runs the numeric tests in seconds
cmake -S . -B "$build_dir" -G Ninja "-DCMAKE_CXX_COMPILER=$compiler" -DCMAKE_BUILD_TYPE=Release \
  -DAANCF_BUILD_BENCHMARKS=OFF "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" \
  "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DNDEBUG" -DAANCF_OPTIMISE_FLAG=-O1 "-DAANCF_SKIP_TESTS=$skipped_tests" \
  "-DAANCF_PROGRAM_ELEMENTS=$program_elements"
cmake --build "$build_dir" -j 2 --target "${targets[@]}"
export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$build_dir" -j2 --output-on-failure --no-tests=error -E "$not_run"
