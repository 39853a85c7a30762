#!/usr/bin/env bash
# Installs the Debian packages aancf needs to build, test and plot, and only
# those that are missing; silent when everything is there.
#   --clang            also clang with its sanitizer runtimes and libFuzzer: what scripts/sanitize-and-test.sh
#                      and scripts/fuzz.sh compile with (--fuzz, its former name, still works)
#   AANCF_SKIP_DEPS=1  skip the check (e.g. on a non-Debian system set up by hand)
set -euo pipefail

packages=(
  cmake g++ ninja-build           # toolchain
  libeigen3-dev                   # core dependency
  libsuitesparse-dev              # CHOLMOD backend (aancf::cholmod)
  libsundials-dev                 # SUNDIALS IDA and KINSOL backend (aancf::sundials, aancf::kinsol)
  libspectra-dev                  # modal analysis: Spectra shift-and-invert eigensolver
  catch2                          # tests
  libcli11-dev nlohmann-json3-dev # examples: command line, result files
  zlib1g-dev                      # examples: CRC-32 of checkpoints (examples/common/checkpoint.hpp)
  libtomlplusplus-dev             # aancf-run: scenario files (toml++)
  libboost-dev                    # tests: Boost.Odeint integrates the elastica references
  python3-matplotlib              # scripts/plot_study.py
  python3-dev python3-venv        # the Python package: its headers, and the virtual environment of its tests
  clang-format                    # scripts/check-format.sh: the tree is formatted (.clang-format)
)
if [[ ${1:-} == --clang || ${1:-} == --fuzz ]]; then
  packages+=(clang libclang-rt-14-dev) # clang++ -fsanitize=address,undefined[,fuzzer]: the runtimes, libFuzzer
fi

if [[ ${AANCF_SKIP_DEPS:-0} == 1 ]]; then
  exit 0
fi
if ! command -v dpkg-query >/dev/null 2>&1; then
  echo "install-deps.sh: not a Debian system (no dpkg-query); install the equivalents of" >&2
  echo "  ${packages[*]}" >&2
  echo "yourself, then rerun with AANCF_SKIP_DEPS=1." >&2
  exit 1
fi

missing=()
for package in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$package" 2>/dev/null || true)
  if [[ $status != installed ]]; then
    missing+=("$package")
  fi
done

if (( ${#missing[@]} == 0 )); then
  exit 0
fi

if [[ $(id -u) -ne 0 ]]; then
  echo "install-deps.sh: missing Debian packages: ${missing[*]}" >&2
  echo "Install them as root:" >&2
  echo "  apt-get update && apt-get install -y --no-install-recommends ${missing[*]}" >&2
  exit 1
fi

echo "install-deps.sh: installing ${missing[*]}"
apt-get update
DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
