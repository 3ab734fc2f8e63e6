#!/usr/bin/env bash
# Builds everything and runs every test: the planner's standalone build (Eigen, OctoMap and OMPL
# only), then the whole project's ctest suite (labels unit, integration, scenario, render,
# browser: the report in headless chromium, skipped without chromium or tools/report/node_modules),
# then the sanitized build and its CI subset (tools/sanitize.sh --ci: ASan, UBSan, LSan;
# build-asan/; docs/hardening.md). DWA3D_SANITIZE_TESTS=all runs the whole sanitized suite
# instead, DWA3D_SANITIZE_TESTS=0 skips it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
werror=ON
echo "== standalone planner build (planner/ alone)"
cmake -S planner -B build/planner-standalone -DCMAKE_BUILD_TYPE=Release -DDWA3D_WERROR="$werror" >/dev/null
cmake --build build/planner-standalone -j2
echo "== ctest"
ctest --test-dir build --output-on-failure -j2 "$@"
case "${DWA3D_SANITIZE_TESTS:-ci}" in
  0) echo "== sanitized tests skipped (DWA3D_SANITIZE_TESTS=0)" ;;
  all) bash tools/sanitize.sh ;;
  *) bash tools/sanitize.sh --ci ;;
esac
