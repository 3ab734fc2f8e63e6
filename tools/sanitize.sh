#!/usr/bin/env bash
# tools/sanitize.sh [--ci] [-j N] [ctest args...]: AddressSanitizer + UndefinedBehaviorSanitizer
# (with float-cast-overflow) and LeakSanitizer over the project (docs/hardening.md, "Sanitizers").
# Builds build-asan/ (-DDWA3D_SANITIZE=address,undefined, -O1 -g1, unity units as tools/build.sh;
# DWA3D_SANITIZE_BUILD names another folder), then runs, sanitized:
#   (default) every test program but the render ones: ctest -L 'unit|integration', the fuzz
#             replays and the bad-input corpus among them (about 37 CPU minutes from cold);
#   --ci      the subset CI runs within its budget: the three programs and the fuzz replays only,
#             ctest -R 'fuzz.replay|bad_inputs' (every parser on its corpus and its regressions,
#             and the 330 hostile inputs through dwa3d-sim, dwa3d-plan and dwa3d-global);
# then three scenarios, one of each family: a wall (wall_lateral, whole), a moving obstacle
# (moving_obstacle_continue, whole) and the start of the tunnel (tunnel, 15 s). Any finding fails:
# sanitizers exit 86, and a sanitizer report on stderr fails a scenario whatever its exit code.
set -euo pipefail
cd "$(dirname "$0")/.."
ci=0
if [ "${1:-}" = "--ci" ]; then
  ci=1
  shift
fi
jobs=2
if [ "${1:-}" = "-j" ]; then
  jobs=$2
  shift 2
fi
build="${DWA3D_SANITIZE_BUILD:-build-asan}"
werror=${DWA3D_WERROR:-OFF}
[ "${CI:-}" = "true" ] && werror=ON
start=$SECONDS

echo "== sanitized build ($build: address,undefined, -O1 -g1)"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" -DDWA3D_SANITIZE=address,undefined \
  -DDWA3D_WERROR="$werror" -DCMAKE_UNITY_BUILD="${DWA3D_UNITY_BUILD:-ON}" >/dev/null
# The test programs: the fuzz replays, and unless --ci every other one that the unit and
# integration labels need (the render tests need EGL: see the docs).
pattern='fuzz'
[ $ci -eq 0 ] && pattern='test\|fuzz'
tests=$(cmake --build "$build" --target help | sed -n "s/^\.\.\. \(\($pattern\)_[A-Za-z0-9_]*\)$/\1/p" |
  grep -vxE 'test_sim_render|test_scenario_results' | tr '\n' ' ')
# shellcheck disable=SC2086  # a list of target names
cmake --build "$build" -j"$jobs" --target dwa3d-sim dwa3d-plan dwa3d-global $tests
echo "sanitize.sh: built in $((SECONDS - start)) s"

# exitcode: a finding is told apart from a run's own exit codes (0 pass, 1 fail, 2 bad input).
export ASAN_OPTIONS=detect_leaks=1:exitcode=86:check_initialization_order=1:strict_init_order=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:exitcode=86
export LSAN_OPTIONS=suppressions=$PWD/tools/lsan.supp:print_suppressions=0:exitcode=86

if [ $ci -eq 1 ]; then
  echo "== sanitized ctest (fuzz replays, bad-input corpus)"
  ctest --test-dir "$build" -R '^(fuzz\.replay|bad_inputs)\.' --output-on-failure -j"$jobs" "$@"
else
  echo "== sanitized ctest (unit, integration)"
  ctest --test-dir "$build" -L '^(unit|integration)$' --output-on-failure -j"$jobs" "$@"
fi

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
echo "sanitize.sh: $((SECONDS - start)) s in all"
exit $status
