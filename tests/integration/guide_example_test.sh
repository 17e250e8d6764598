#!/usr/bin/env bash
# The plugin guide (docs/plugin-guide.md), step by step, on its example:
# install vfix into a prefix, build docs/examples/standoff against it with
# find_package(vfix) using the guide's two commands, list it, run it on the
# reference phantom, and validate it with the conformance suite.
# Arguments: <vfix build dir> <source dir of the example>.
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
say() { echo "guide: $*"; }
fail() { echo "guide: FAIL: $*" >&2; exit 1; }

# 1. Install (the guide: cmake --install build/release --prefix /opt/vfix).
cmake --install "$build" --prefix "$prefix" >/dev/null
vfix="$prefix/bin/vfix"
phantom="$prefix/share/vfix/assets/phantom.stl"
test -x "$vfix" || fail "no $vfix after install"
test -f "$phantom" || fail "no $phantom after install"

# 2. Build out of tree, with the guide's commands and nothing more.
cd "$work"
cmake -S "$src" -B build-standoff -DCMAKE_PREFIX_PATH="$prefix" >"$work/configure.log" 2>&1 ||
  { cat "$work/configure.log" >&2; fail "configure"; }
cmake --build build-standoff >"$work/build.log" 2>&1 || { cat "$work/build.log" >&2; fail "build"; }
plugin_dir="$work/build-standoff"
test -f "$plugin_dir/standoff.so" || fail "no standoff.so in $plugin_dir"
say "built $plugin_dir/standoff.so against $prefix"

# 3. List it, with its schema.
"$vfix" plugins --plugins "$plugin_dir" > "$work/plugins.txt"
grep -q "standoff" "$work/plugins.txt" || { cat "$work/plugins.txt" >&2; fail "vfix plugins does not list standoff"; }
"$vfix" plugins --plugins "$plugin_dir" --json > "$work/plugins.json"
for word in '"standoff"' '"height"' '"deadband"' '"engage"' '"surface"'; do
  grep -q "$word" "$work/plugins.json" || fail "vfix plugins --json has no $word"
done
if grep -qi "refus" "$work/plugins.txt"; then cat "$work/plugins.txt" >&2; fail "a plugin was refused"; fi
say "vfix plugins lists standoff"

# 4. Run it on the reference phantom.
"$vfix" run --plugins "$plugin_dir" --fixture standoff --seconds 0.2 --json --no-rt \
  --model "surface=$phantom,units=mm" --set standoff.height=2mm > "$work/run.json" ||
  fail "vfix run with standoff"
grep -q '"ticks"' "$work/run.json" || { cat "$work/run.json" >&2; fail "no ticks in the run report"; }
say "vfix run ran standoff on $phantom"
# Without its model it refuses to start, saying which.
if "$vfix" run --plugins "$plugin_dir" --fixture standoff --seconds 0.2 --no-rt \
    2> "$work/run.err" >/dev/null; then
  fail "standoff ran with no surface model"
fi
grep -q "surface" "$work/run.err" || { cat "$work/run.err" >&2; fail "the refusal does not name the model"; }
say "without a model: $(head -1 "$work/run.err")"

# 5. Validate it.
"$vfix" conform --json "$plugin_dir/standoff.so" > "$work/conform.json" ||
  { cat "$work/conform.json" >&2; fail "vfix conform failed standoff"; }
say "vfix conform passes standoff"
echo "the plugin guide's example builds out of tree against the installed vfix and runs"
