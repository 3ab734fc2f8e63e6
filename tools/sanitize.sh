#!/usr/bin/env bash
# tools/sanitize.sh [-j N] [ctest args...]: AddressSanitizer + UndefinedBehaviorSanitizer (with
# float-cast-overflow) and LeakSanitizer over the project (docs/hardening.md, "Sanitizers").
# Builds build-asan/ (-DDWA3D_SANITIZE=address,undefined, -O1 -g; dwa3d-sim, the planner's tools,
# the test programs and the fuzz replays, not the benchmarks nor the render tests), then runs the
# unit and integration tests (ctest -L 'unit|integration') and three scenarios, one of each
# family, cut short: a wall (wall_lateral, whole), a moving obstacle (moving_obstacle_continue,
# whole) and the start of the tunnel (tunnel, 15 s). Any finding fails: sanitizers exit 86, and a
# sanitizer report on stderr fails a scenario whatever its exit code. tools/test.sh runs it under
# CI.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=2
if [ "${1:-}" = "-j" ]; then
  jobs=$2
  shift 2
fi
build="build-asan"
werror=${DWA3D_WERROR:-OFF}
[ "${CI:-}" = "true" ] && werror=ON

echo "== sanitized build ($build: address,undefined, -O1 -g)"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" -DDWA3D_SANITIZE=address,undefined \
  -DDWA3D_WERROR="$werror" >/dev/null
# The test programs the unit and integration labels need, the fuzz replays among them (the render
# tests need EGL: see the docs).
tests=$(cmake --build "$build" --target help | sed -n 's/^\.\.\. \(\(test\|fuzz\)_[A-Za-z0-9_]*\)$/\1/p' |
  grep -vxE 'test_renderer|test_snapshots_cli|test_scenario_results' | tr '\n' ' ')
# shellcheck disable=SC2086  # a list of target names
cmake --build "$build" -j"$jobs" --target dwa3d-sim dwa3d-plan dwa3d-global $tests

# exitcode: a finding is told apart from a run's own exit codes (0 pass, 1 fail, 2 bad input).
export ASAN_OPTIONS=detect_leaks=1:exitcode=86:check_initialization_order=1:strict_init_order=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:exitcode=86
export LSAN_OPTIONS=suppressions=$PWD/tools/lsan.supp:print_suppressions=0:exitcode=86

echo "== sanitized ctest (unit, integration)"
ctest --test-dir "$build" -L '^(unit|integration)$' --output-on-failure -j"$jobs" "$@"

echo "== sanitized scenarios"
status=0
fly() {  # fly NAME EXPECTED_EXIT_CODES [--set ...]
  local name=$1 expected=$2
  shift 2
  local out=$build/runs/$name rc=0
  "$build/bin/dwa3d-sim" run "scenarios/$name.yaml" --out "$out" "$@" \
    >"$build/runs/$name.log" 2>&1 || rc=$?
  if grep -qE 'Sanitizer|runtime error:' "$build/runs/$name.log" || [[ " $expected " != *" $rc "* ]]; then
    echo "FAILED: $name (exit $rc, expected $expected):"
    cat "$build/runs/$name.log"
    status=1
  else
    echo "ok: $name (exit $rc) $(head -1 "$build/runs/$name.log")"
  fi
}
mkdir -p "$build/runs"
fly wall_lateral 0
fly moving_obstacle_continue 0
fly tunnel "0 1" --set time_limit_s=15  # the start of the tunnel: a fail for want of time
exit $status
