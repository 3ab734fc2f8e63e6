#!/usr/bin/env bash
# Installs the dependencies (tools/setup.sh) and builds everything into build/ (programs in
# build/bin/). Warnings are errors under CI (CI=true) or with DWA3D_WERROR=ON. Each target's
# sources compile as unity units (CMAKE_UNITY_BUILD, up to 8 files each: a cold build in a quarter
# less compiler time, docs/performance.md "CI"); DWA3D_UNITY_BUILD=OFF compiles file by file, the
# quicker rebuild after editing one file.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
werror=${DWA3D_WERROR:-OFF}
[ "${CI:-}" = "true" ] && werror=ON
unity=${DWA3D_UNITY_BUILD:-ON}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DDWA3D_WERROR="$werror" \
  -DCMAKE_UNITY_BUILD="$unity" >/dev/null
cmake --build build -j2
