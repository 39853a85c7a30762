#!/usr/bin/env bash
# Checks that every C++ file of the tree is formatted as .clang-format says (Debian's clang-format 14);
# prints the files that are not and exits non-zero. With --fix, formats them in place.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
clang_format=${CLANG_FORMAT:-clang-format}
if ! command -v "$clang_format" >/dev/null 2>&1; then
  echo "check-format.sh: $clang_format not found (Debian: clang-format; scripts/install-deps.sh installs it)" >&2
  exit 1
fi
mapfile -t files < <(find include examples bench tests instances python/src \( -name '*.hpp' -o -name '*.cpp' \) \
  -not -path '*/corpus/*' | sort)
if [[ ${1:-} == --fix ]]; then
  "$clang_format" -i "${files[@]}"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  if ! "$clang_format" --dry-run -Werror "$f" >/dev/null 2>&1; then bad+=("$f"); fi
done
if (( ${#bad[@]} > 0 )); then
  echo "check-format.sh: ${#bad[@]} of ${#files[@]} files are not formatted (bash scripts/check-format.sh --fix):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check-format.sh: ${#files[@]} files formatted"
