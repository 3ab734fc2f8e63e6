#!/usr/bin/env bash
# Builds everything and runs every test: the planner's standalone build (Eigen, OctoMap and OMPL
# only), then the whole project's ctest suite (labels unit, integration, scenario, render,
# browser: the report in headless chromium, skipped without chromium or tools/report/node_modules),
# then, with DWA3D_SANITIZE_TESTS=1, the sanitized build and its tests (tools/sanitize.sh: ASan,
# UBSan, LSan; build-asan/). Off by default until its cost fits CI's budget (docs/hardening.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
werror=ON
echo "== standalone planner build (planner/ alone)"
cmake -S planner -B build/planner-standalone -DCMAKE_BUILD_TYPE=Release -DDWA3D_WERROR="$werror" >/dev/null
cmake --build build/planner-standalone -j2
echo "== ctest"
ctest --test-dir build --output-on-failure -j2 "$@"
if [ "${DWA3D_SANITIZE_TESTS:-0}" = "1" ]; then
  bash tools/sanitize.sh
fi
