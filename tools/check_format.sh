#!/usr/bin/env bash
# Checks that every C++ source of the project is formatted by .clang-format (Google base, 100
# columns). Prints the offending places and exits 1 if any; `tools/check_format.sh --fix` rewrites
# them. Files are the tracked ones when this is a git checkout, else every .cc/.h under the
# project's own directories.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || { echo "check_format.sh: clang-format not found" >&2; exit 2; }
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files -- '*.cc' '*.h')
else
  mapfile -t files < <(find planner sim tests tools -name node_modules -prune -o \
    \( -name '*.cc' -o -name '*.h' \) -print | sort)
fi
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
clang-format --dry-run --Werror "${files[@]}"
echo "check_format.sh: ${#files[@]} files formatted"
