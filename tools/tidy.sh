#!/usr/bin/env bash
# tools/tidy.sh [-p BUILD] [-j N] [FILE...]: clang-tidy (.clang-tidy at the root) over the
# planner's sources, planner/src and planner/tools (or the FILEs given), with the
# compile_commands.json of BUILD, which must compile file by file (-DCMAKE_UNITY_BUILD=OFF: the
# build/ of tools/build.sh has unity units instead). Without -p it configures the standalone
# planner into build/tidy (configure only, a few seconds; nothing is compiled). Any finding fails
# (exit 1).
# About 2.5 minutes on 2 cores (docs/packaging.md, "clang-tidy"), so not run by the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
build=""
jobs=2
while [ $# -gt 0 ]; do
  case "$1" in
    -p) build=$2; shift 2 ;;
    -j) jobs=$2; shift 2 ;;
    *) break ;;
  esac
done
if ! command -v clang-tidy >/dev/null; then
  echo "tidy.sh: clang-tidy not found (tools/setup.sh installs it)" >&2
  exit 2
fi
if [ -z "$build" ]; then
  build=build/tidy
  [ -f "$build/compile_commands.json" ] ||
    cmake -S planner -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
      -DCMAKE_UNITY_BUILD=OFF >/dev/null
fi
if [ ! -f "$build/compile_commands.json" ]; then
  echo "tidy.sh: no $build/compile_commands.json (configure with -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)" >&2
  exit 2
fi
if [ $# -gt 0 ]; then
  files=("$@")
else
  mapfile -t files < <(find planner/src planner/tools -name '*.cc' | sort)
fi
echo "tidy.sh: ${#files[@]} files, $build/compile_commands.json, -j$jobs"
printf '%s\n' "${files[@]}" |
  xargs -P "$jobs" -n 1 clang-tidy -p "$build" --quiet --warnings-as-errors='*' 2>/dev/null ||
  { echo "tidy.sh: findings above" >&2; exit 1; }
echo "tidy.sh: clean"
