#!/usr/bin/env bash
# Fuzzes the command-line parsing and validation of the example programs (tests/fuzz/program_options.fuzz.cpp)
# or the scenario files of aancf-run (tests/fuzz/scenario.fuzz.cpp) with libFuzzer, AddressSanitizer and
# UndefinedBehaviorSanitizer (clang), for a bounded time, and merges what it finds into the corpus kept in
# tests/fuzz/corpus/<target> (replayed by ctest, fuzz.<target>.replay). A finding stops the run and leaves
# crash-* / timeout-* files in the build folder; fix it, add the input to the corpus, rerun.
#   scripts/fuzz.sh [SECONDS] [TARGET]   default 60 s, target program_options (or scenario)
#   AANCF_FUZZ_BUILD_DIR                 build folder (default: build-fuzz)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

seconds=${1:-60}
target=${2:-program_options}
build_dir=${AANCF_FUZZ_BUILD_DIR:-build-fuzz}
corpus=tests/fuzz/corpus/$target
case $target in
  program_options) max_len=512; extra=() ;;
  scenario) max_len=4096; extra=(-I examples/run examples/run/scenario.cpp -DTOML_HEADER_ONLY=0 -DTOML_SHARED_LIB=1 -ltomlplusplus) ;;
  *) echo "fuzz.sh: unknown target $target (program_options or scenario)" >&2; exit 2 ;;
esac

bash scripts/install-deps.sh --fuzz
mkdir -p "$build_dir"
fuzzer="$build_dir/${target}_fuzz"
sanitizers=fuzzer,address,undefined,float-cast-overflow
sources=(include examples/common examples/falling_cable examples/taut_pulse examples/run tests/fuzz)
if [[ ! -x $fuzzer || -n $(find "${sources[@]}" -name '*.?pp' -newer "$fuzzer" | head -n 1) ]]; then
  echo "fuzz.sh: building $fuzzer (clang++, -fsanitize=$sanitizers)"
  clang++ -std=c++17 -O1 -g -fno-omit-frame-pointer -fsanitize=$sanitizers -fno-sanitize-recover=all \
    -DNDEBUG -I include -I examples/common -I examples/falling_cable -I examples/taut_pulse \
    -isystem /usr/include/eigen3 "tests/fuzz/$target.fuzz.cpp" "${extra[@]}" -o "$fuzzer"
fi

work="$build_dir/corpus"
rm -rf "$work"
mkdir -p "$work"
echo "fuzz.sh: fuzzing for $seconds s (new inputs in $work)"
# -rss_limit_mb: a run the validation lets through must not need more; -timeout: per input [s]
"$fuzzer" -max_total_time="$seconds" -max_len=$max_len -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -dict=tests/fuzz/$target.dict -artifact_prefix="$build_dir/" "$work" "$corpus"

# keep the inputs that add coverage (libFuzzer's merge: into the first folder, from the others)
before=$(ls "$corpus" | wc -l)
"$fuzzer" -merge=1 -max_len=$max_len -timeout=10 "$corpus" "$work" >"$build_dir/merge.log" 2>&1
echo "fuzz.sh: corpus $corpus: $before -> $(ls "$corpus" | wc -l) inputs"
