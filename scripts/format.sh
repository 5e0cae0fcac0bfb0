#!/usr/bin/env bash
# Formats every C++ source of the tree with the repository's .clang-format.
# Usage: scripts/format.sh          (rewrite files)
#        scripts/format.sh --check  (exit 1 if anything would change)
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.h' '*.cc' '*.cpp' '*.hpp')
[ ${#files[@]} -gt 0 ] || exit 0
if [ "${1:-}" = "--check" ]; then
  clang-format --dry-run --Werror "${files[@]}"
else
  clang-format -i "${files[@]}"
fi
