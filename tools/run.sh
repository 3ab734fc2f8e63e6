#!/usr/bin/env bash
# The main job: install, build, then fly the scenario suite (scenarios/*.yaml) headless and print
# its table; results in runs/ (one folder per scenario, junit.xml, suite.json).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
build/bin/dwa3d-sim suite scenarios --out runs
