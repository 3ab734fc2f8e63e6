#!/usr/bin/env bash
# Builds everything and runs every test: the planner's standalone build (Eigen, OctoMap and OMPL
# only), then the whole project's ctest suite (labels unit, integration, scenario, render,
# browser: the report in headless chromium, skipped without chromium or tools/report/node_modules),
# then the sanitized build and its tests (tools/sanitize.sh: ASan, UBSan, LSan; build-asan/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
werror=ON
echo "== standalone planner build (planner/ alone)"
cmake -S planner -B build/planner-standalone -DCMAKE_BUILD_TYPE=Release -DDWA3D_WERROR="$werror" >/dev/null
cmake --build build/planner-standalone -j2
echo "== ctest"
ctest --test-dir build --output-on-failure -j2 "$@"
bash tools/sanitize.sh
