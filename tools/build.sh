#!/usr/bin/env bash
# Installs the dependencies (tools/setup.sh) and builds everything into build/ (programs in
# build/bin/). Warnings are errors under CI (CI=true) or with DWA3D_WERROR=ON.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
werror=${DWA3D_WERROR:-OFF}
[ "${CI:-}" = "true" ] && werror=ON
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DDWA3D_WERROR="$werror" >/dev/null
cmake --build build -j2
