#!/usr/bin/env bash
# ctest figures.from_fresh_run: test_figures.sh BIN_DIR SOURCE_DIR WORK_DIR.
# Runs test_figures.py with the first of $DWA3D_PYTHON, python3 and /usr/bin/python3 that has
# matplotlib, numpy, scipy and yaml (a pyenv or venv python3 first on PATH often lacks Debian's
# python3-matplotlib, python3-numpy, python3-scipy and python3-yaml).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
for py in "${DWA3D_PYTHON:-}" python3 /usr/bin/python3; do
  if [ -n "$py" ] && "$py" -c 'import matplotlib, numpy, scipy, yaml' 2>/dev/null; then
    exec "$py" "$here/test_figures.py" "$@"
  fi
done
echo "test_figures.sh: no python3 with matplotlib, numpy, scipy and yaml" \
  "(Debian: python3-matplotlib python3-numpy python3-scipy python3-yaml)" >&2
exit 1
