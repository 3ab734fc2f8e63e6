#!/usr/bin/env bash
# tools/fuzz.sh [SECONDS] [HARNESS...]: builds the libFuzzer harnesses (tests/fuzz, clang,
# build-fuzz/) and runs each for SECONDS (default 60) on a copy of its corpus, with its
# dictionary, a 10 s per-input timeout and a 2 GB memory limit. FUZZ_RUNS=N stops each harness
# after N executions instead, if that comes first (FUZZ_RUNS=1000000 tools/fuzz.sh 3600). Never
# pause a campaign (SIGSTOP): the per-input timeout is wall-clock, so it would report hangs that
# are not. New crash inputs are left in build-fuzz/findings/<harness>/ and named with the
# harness; exit 1 on any finding.
# Interesting new inputs stay in build-fuzz/corpus/<harness>/ (merge them into tests/fuzz/corpus
# with -merge=1 when they add coverage; keep the committed corpora small).
set -uo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"
# The path-based harnesses write each input to a scratch file: tmpfs is ~3x faster than disk.
[ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && export TMPDIR=/dev/shm
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DDWA3D_FUZZ=ON \
  "${launcher[@]}" >/dev/null || exit 2
all=$(sed -n 's/^ *"\(fuzz_[a-z_]*\):.*/\1/p' tests/fuzz/CMakeLists.txt)
harnesses=("$@")
[ ${#harnesses[@]} -eq 0 ] && read -r -a harnesses <<<"$(echo $all)"
cmake --build build-fuzz -j"$(nproc)" --target "${harnesses[@]}" || exit 2

# The dictionary of each harness (tests/fuzz/dict).
dict_of() {
  case "$1" in
    fuzz_scenario_yaml) echo scenario_yaml.dict ;;
    fuzz_sweep_file) echo sweep_file.dict ;;
    fuzz_plan_case | fuzz_global_case) echo case.dict ;;
    fuzz_beam_metadata | fuzz_lidar_config) echo lidar_json.dict ;;
    fuzz_command_csv) echo command_csv.dict ;;
    fuzz_mesh_obj) echo obj.dict ;;
    fuzz_mjcf_include) echo mjcf.dict ;;
  esac
}

failed=()
for h in "${harnesses[@]}"; do
  corpus="build-fuzz/corpus/$h" findings="build-fuzz/findings/$h"
  mkdir -p "$corpus" "$findings"
  cp -n tests/fuzz/corpus/"$h"/* "$corpus"/ 2>/dev/null
  args=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536
        -artifact_prefix="$findings/$h-" -print_final_stats=1)
  [ -n "${FUZZ_RUNS:-}" ] && args+=(-runs="$FUZZ_RUNS")
  d=$(dict_of "$h")
  [ -n "$d" ] && args+=(-dict="tests/fuzz/dict/$d")
  echo "== $h: ${seconds} s"
  before=$(ls "$findings" | wc -l)
  build-fuzz/bin/"$h" "${args[@]}" "$corpus" >"build-fuzz/$h.log" 2>&1
  rc=$?
  grep -E '^stat::(number_of_executed_units|average_exec_per_sec)|^#[0-9]+ *DONE' "build-fuzz/$h.log"
  after=$(ls "$findings" | wc -l)
  if [ $rc -ne 0 ] || [ "$after" -ne "$before" ]; then
    echo "$h: FINDING (exit $rc); inputs in $findings, log in build-fuzz/$h.log"
    failed+=("$h")
  fi
done
if [ ${#failed[@]} -ne 0 ]; then
  echo "findings in: ${failed[*]}"
  exit 1
fi
echo "no findings"
