#!/usr/bin/env bash
# Installs every dependency of dwa3d-sitl from Debian 12's archive, then the report's front-end
# (tools/report: three.js, esbuild, puppeteer-core, pixelmatch, pngjs, pinned by its
# package-lock.json) from the npm registry with `npm ci`, and bundles the 3D viewer
# (tools/report/dist/replay.js). Safe to run twice: packages already present are skipped, npm ci
# runs only when the lock file changed, and nothing else is downloaded.
set -euo pipefail

packages=(
  build-essential cmake pkg-config clang-format clang-tidy
  libeigen3-dev liboctomap-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libode-dev
  libmujoco-dev libqhull-dev
  libembree-dev
  libegl-dev libegl-mesa0 libgl1-mesa-dri libpng-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libyaml-cpp-dev libcli11-dev
  python3 python3-matplotlib python3-numpy python3-scipy python3-yaml
  ffmpeg parallel
  chromium
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

# Node.js and npm for the report's front-end: Debian's own unless a node is already there.
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup.sh: all ${#packages[@]} packages already installed"
else
  export DEBIAN_FRONTEND=noninteractive
  echo "setup.sh: installing ${missing[*]}"
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# The report's npm packages, exactly as locked; again only when the lock file changed.
report="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/report"
stamp="$report/node_modules/.dwa3d-lock.sha256"
want="$(sha256sum "$report/package-lock.json" | cut -d' ' -f1)"
if [ "$(cat "$stamp" 2>/dev/null || true)" != "$want" ]; then
  echo "setup.sh: npm ci in tools/report"
  (cd "$report" && npm ci --no-audit --no-fund --loglevel=error)
  echo "$want" >"$stamp"
else
  echo "setup.sh: tools/report/node_modules matches package-lock.json"
fi
# The viewer bundle (about a second).
(cd "$report" && node build.js)
echo "setup.sh: built tools/report/dist/replay.js"
