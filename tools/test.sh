#!/usr/bin/env bash
# Builds everything and runs every test: the planner's standalone build (Eigen, OctoMap and OMPL
# only), then the whole project's ctest suite (labels unit, integration, scenario, render,
# browser: the report in headless chromium, skipped without chromium or tools/report/node_modules),
# and, beside all of it from the start, the sanitized build and its CI subset (tools/sanitize.sh
# --ci: ASan, UBSan, LSan; build-asan/, log in build-asan/sanitize.log; docs/hardening.md). It
# runs in its own session: where the kernel shares CPU time by session (autogroup, Debian's
# default) the two halves get one share each, elsewhere its nice 10 lets the rest go first.
# DWA3D_SANITIZE_TESTS=all runs the whole sanitized suite instead, DWA3D_SANITIZE_TESTS=0 skips
# it. Fails if any part fails.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh

sanitized_pid=""
mode="${DWA3D_SANITIZE_TESTS:-ci}"
if [ "$mode" != "0" ]; then
  args=(--ci)
  [ "$mode" = "all" ] && args=()
  mkdir -p build-asan
  echo "== sanitized build and tests started beside the rest (build-asan/sanitize.log)"
  # Its own session and process group, so that a failure here stops all of it.
  setsid nice -n 10 bash tools/sanitize.sh "${args[@]}" >build-asan/sanitize.log 2>&1 &
  sanitized_pid=$!
  trap 'kill -- -"$sanitized_pid" 2>/dev/null || true' EXIT
fi
bash tools/build.sh

status=0
werror=ON
# The library file by file (no unity units), so that a planner source that leans on another's
# includes fails; planner/'s tools compile in the whole build above (their configure runs here).
echo "== standalone planner build (planner/ alone, the library)"
cmake -S planner -B build/planner-standalone -DCMAKE_BUILD_TYPE=Release -DDWA3D_WERROR="$werror" \
  -DCMAKE_UNITY_BUILD=OFF >/dev/null
cmake --build build/planner-standalone -j2 --target dwa3d_planner || status=1
echo "== ctest"
ctest --test-dir build --output-on-failure -j2 "$@" || status=1

if [ -n "$sanitized_pid" ]; then
  echo "== waiting for the sanitized build and tests"
  if wait "$sanitized_pid"; then
    grep -E '^(sanitize\.sh:|ok:|[0-9]+% tests passed)' build-asan/sanitize.log || true
  else
    echo "== sanitized build or tests FAILED (build-asan/sanitize.log):"
    tail -n 200 build-asan/sanitize.log
    status=1
  fi
else
  echo "== sanitized tests skipped (DWA3D_SANITIZE_TESTS=0)"
fi
exit $status
