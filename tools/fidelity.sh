#!/usr/bin/env bash
# tools/fidelity.sh [RUNS_DIR]: flies the paper's experiments (scenarios/sweeps/fidelity_walls.yaml
# and fidelity_scenes.yaml: 220 runs, 5 seeds, the default mode and dwa.as_published) into
# RUNS_DIR (default runs/fidelity) and writes docs/fidelity.md with tools/fidelity_report.py.
# Resumable: a second call finishes what a killed one left (dwa3d-sim sweep --resume).
# DWA3D_SIM (default build/bin/dwa3d-sim) and JOBS (default 2) choose the program and the
# parallelism. About 60 min with JOBS=2 on a 2-core machine.
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-runs/fidelity}"
sim="${DWA3D_SIM:-build/bin/dwa3d-sim}"
for part in walls scenes; do
  # Exit 1: every run finished, some crashed, timed out or hit an error; the report lists them.
  "$sim" sweep "scenarios/sweeps/fidelity_$part.yaml" --out "$runs/$part" -j "${JOBS:-2}" \
    --resume || [ $? -eq 1 ]
done
python3 tools/fidelity_report.py "$runs/walls" "$runs/scenes" --out docs/fidelity.md \
  --command "\`tools/fidelity.sh $runs\` at $(git describe --always --dirty 2>/dev/null || echo '?')"
echo "fidelity.sh: wrote docs/fidelity.md from $runs"
