#!/usr/bin/env bash
# The installed layout (docs/testing.md): `cmake --install BUILD --prefix TMP` gives
# TMP/bin/dwa3d-sim and TMP/share/dwa3d/models, and that program finds its default vehicle model
# there from any working directory: `fly` flies it (the same state as with the source tree's model
# named explicitly) and `run` builds its world on it (world.xml includes TMP's model, not the
# source tree's). Usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(realpath "$1")
src=$(realpath "$2")
tmp=$(realpath "$(mktemp -d "${TMPDIR:-/tmp}/dwa3d_install_XXXXXX")")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "install_test: $*" >&2; exit 1; }

prefix="$tmp/prefix"
cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install failed"; }
sim="$prefix/bin/dwa3d-sim"
model="$prefix/share/dwa3d/models/hexarotor_f550.xml"
[ -x "$sim" ] || fail "$sim: not installed"
[ -f "$model" ] || fail "$model: not installed"
cmp -s "$model" "$src/models/hexarotor_f550.xml" || fail "$model differs from the source tree's"

# From a working directory that holds nothing of the project.
work="$tmp/elsewhere"
mkdir -p "$work"
cd "$work"
printf 't,vx,vz,wz\n0,0.5,0,0\n1,0,0,0\n' >commands.csv
"$sim" fly --commands commands.csv --out state.csv 2>fly.err || { cat fly.err; fail "fly with the default model failed"; }
"$sim" fly --commands commands.csv --out state_src.csv --model "$src/models/hexarotor_f550.xml"
[ "$(wc -l <state.csv)" -gt 100 ] || fail "fly wrote $(wc -l <state.csv) lines"
cmp -s state.csv state_src.csv || fail "fly with the installed model differs from the source tree's"

code=0
"$sim" run "$src/tests/data/batch/tiny.yaml" --out run --set time_limit_s=1 >run.log 2>run.err || code=$?
[ "$code" -le 1 ] || { cat run.err; fail "run with the default model exited $code"; }
[ -f run/summary.json ] || fail "run wrote no summary.json"
grep -q "${model#/}\"" run/world.xml || { grep include run/world.xml; fail "world.xml does not include $model"; }
if grep -q "${src#/}/models/" run/world.xml; then fail "world.xml includes the source tree's model"; fi
echo "install_test: $sim found $model from $work (fly, run)"
