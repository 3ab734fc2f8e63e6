#!/usr/bin/env bash
# The report in a real browser (ctest label browser): flies tests/data/batch/tiny.yaml with
# --record replay, as a suite and as a two-run sweep, writes their reports, and drives Debian's
# chromium (headless, puppeteer-core) over them: browser_test.js; exports the run to MCAP and
# reads it back: mcap_test.js.
#   browser_test.sh DWA3D_SIM SOURCE_DIR WORK_DIR [--update]
# Exit 77 (ctest SKIP_RETURN_CODE) only when chromium or tools/report/node_modules is absent.
set -euo pipefail
exe=$1 src=$2 work=$3
shift 3
report="$src/tools/report"
if [ ! -x /usr/bin/chromium ]; then echo "SKIP: /usr/bin/chromium is not installed (tools/setup.sh)"; exit 77; fi
if [ ! -d "$report/node_modules/puppeteer-core" ]; then
  echo "SKIP: tools/report/node_modules is absent (tools/setup.sh runs npm ci)"; exit 77
fi
(cd "$report" && node build.js)  # the viewer as the sources are now
rm -rf "$work"
mkdir -p "$work/scenarios"
cp "$src/tests/data/batch/tiny.yaml" "$work/scenarios/"
rc=0
"$exe" run "$work/scenarios/tiny.yaml" --out "$work/run" --record replay >"$work/run.log" || rc=$?
[ "$rc" -le 1 ] || { cat "$work/run.log"; echo "run exited $rc"; exit 1; }
"$exe" report "$work/run"
"$exe" suite "$work/scenarios" --out "$work/suite" >"$work/suite.log" || [ $? -eq 1 ]
cat >"$work/sweep.yaml" <<YAML
name: browser
scenarios: [$work/scenarios/tiny.yaml]
grid:
  - time_limit_s: [3, 10]
seeds: [1]
timeout_s: 120
YAML
"$exe" sweep "$work/sweep.yaml" --out "$work/sweep" >"$work/sweep.log" || [ $? -eq 1 ]
# The run as MCAP (tools/report/mcap_export.js), read back with @mcap/core.
node "$src/tests/report/mcap_test.js" "$work/run" "$work/run.mcap"
exec node "$src/tests/report/browser_test.js" --work "$work" --refs "$src/tests/data/report" "$@"
