#!/usr/bin/env bash
# Fuzzes a reader of user input with libFuzzer, AddressSanitizer and UndefinedBehaviorSanitizer (clang), for a
# bounded time, and merges what it finds into the corpus kept in tests/fuzz/corpus/TARGET (replayed by ctest,
# fuzz.TARGET.replay). Targets:
#   program_options   the command-line parsing and validation of the example programs (program_options.fuzz.cpp)
#   checkpoint        checkpoint files: header, checksum, decoding, restore (checkpoint.fuzz.cpp)
#   scenario          the scenario files of aancf-run (scenario.fuzz.cpp)
# A finding stops the run and leaves crash-* / timeout-* files in the build folder; fix it, add the input
# to the corpus, rerun.
#   scripts/fuzz.sh [SECONDS] [TARGET]     default 60 s, program_options
#   AANCF_FUZZ_BUILD_DIR                   build folder (default: build-fuzz)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

seconds=${1:-60}
target=${2:-program_options}
build_dir=${AANCF_FUZZ_BUILD_DIR:-build-fuzz}
corpus=tests/fuzz/corpus/$target
case $target in
  program_options) options=(-max_len=512 -dict=tests/fuzz/program_options.dict); extra=() ;;
  checkpoint) options=(-max_len=32768); extra=() ;;  # the seeds are checkpoints of 6 to 16 elements (6-12 kB)
  scenario) options=(-max_len=4096 -dict=tests/fuzz/scenario.dict)
            extra=(-DTOML_HEADER_ONLY=0 -DTOML_SHARED_LIB=1 -ltomlplusplus) ;;
  *) echo "fuzz.sh: unknown target $target (program_options, checkpoint, scenario)" >&2; exit 2 ;;
esac

bash scripts/install-deps.sh --clang
mkdir -p "$build_dir"
fuzzer="$build_dir/${target}_fuzz"
sanitizers=fuzzer,address,undefined,float-cast-overflow
sources=(include examples/common examples/falling_cable examples/taut_pulse examples/run tests/fuzz)
if [[ ! -x $fuzzer || -n $(find "${sources[@]}" -name '*.?pp' -newer "$fuzzer" | head -n 1) ]]; then
  echo "fuzz.sh: building $fuzzer (clang++, -fsanitize=$sanitizers)"
  clang++ -std=c++17 -O1 -g -fno-omit-frame-pointer -fsanitize=$sanitizers -fno-sanitize-recover=all \
    -DNDEBUG -I include -I examples/common -I examples/falling_cable -I examples/taut_pulse \
    -isystem /usr/include/eigen3 "tests/fuzz/$target.fuzz.cpp" "${extra[@]}" -o "$fuzzer" -lz
fi

work="$build_dir/corpus-$target"
rm -rf "$work"
mkdir -p "$work"
echo "fuzz.sh: fuzzing $target for $seconds s (new inputs in $work)"
# -rss_limit_mb: a run the validation lets through must not need more; -timeout: per input [s]
"$fuzzer" -max_total_time="$seconds" "${options[@]}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$build_dir/" "$work" "$corpus"

# keep the inputs that add coverage (libFuzzer's merge: into the first folder, from the others)
before=$(ls "$corpus" | wc -l)
"$fuzzer" -merge=1 "${options[0]}" -timeout=10 "$corpus" "$work" >"$build_dir/merge-$target.log" 2>&1
echo "fuzz.sh: corpus $corpus: $before -> $(ls "$corpus" | wc -l) inputs"
