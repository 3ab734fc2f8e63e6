#!/usr/bin/env bash
# Installs every dependency of dwa3d-sitl from Debian 12's archive. Safe to run twice:
# packages already present are skipped, and nothing is downloaded outside apt.
set -euo pipefail

packages=(
  build-essential cmake pkg-config clang-format
  libeigen3-dev liboctomap-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libode-dev
  libmujoco-dev libqhull-dev
  libembree-dev
  libegl-dev libegl-mesa0 libgl1-mesa-dri libpng-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libyaml-cpp-dev libcli11-dev
  python3 python3-matplotlib python3-numpy python3-yaml
  ffmpeg parallel
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup.sh: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
echo "setup.sh: installing ${missing[*]}"
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
