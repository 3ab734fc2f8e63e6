#!/usr/bin/env bash
# The main job: build, then run DWA-3D on a shipped planning case and print its decision.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
build/bin/dwa3d-plan --case tests/data/cases/wall_ahead_vertical.json
