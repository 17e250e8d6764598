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
"$vfix" plugins --plugins "$plugin_dir" > "$work/plugins.txt" 2> "$work/plugins.err"
grep -q "standoff" "$work/plugins.txt" || { cat "$work/plugins.txt" >&2; fail "vfix plugins does not list standoff"; }
"$vfix" plugins --plugins "$plugin_dir" --json > "$work/plugins.json"
for word in '"standoff"' '"height"' '"deadband"' '"engage"' '"surface"'; do
  grep -q "$word" "$work/plugins.json" || fail "vfix plugins --json has no $word"
done
# The loader's refusals ("vfix: refused FILE: why") go to stderr; the
# listing's own text may say "refused" in a parameter's description.
if grep -q "^vfix: refused" "$work/plugins.err"; then cat "$work/plugins.err" >&2; fail "a plugin was refused"; fi
say "vfix plugins lists standoff"
# The guide's command shows standoff's block alone, as the guide prints it.
"$vfix" plugins standoff --plugins "$plugin_dir" > "$work/one.txt"
head -1 "$work/one.txt" | grep -q "^fixture standoff 1.0.0: Holds the tool" ||
  { cat "$work/one.txt" >&2; fail "vfix plugins standoff does not start with its block"; }
grep -q "^  height     real   m      0.002      \[0, 0.05\]" "$work/one.txt" ||
  { cat "$work/one.txt" >&2; fail "vfix plugins standoff: the height row"; }
if grep -q "KIND\|wall" "$work/one.txt"; then cat "$work/one.txt" >&2; fail "vfix plugins standoff shows more than standoff"; fi
if "$vfix" plugins standof --plugins "$plugin_dir" > /dev/null 2> "$work/none.err"; then fail "vfix plugins standof"; fi
grep -q "no plugin named 'standof' (did you mean 'standoff'?)" "$work/none.err" ||
  { cat "$work/none.err" >&2; fail "vfix plugins standof: no suggestion"; }
say "vfix plugins standoff shows standoff alone"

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
# The guide's two --set mistakes, refused before the run with its words.
for set in "height=2:standoff.height: 2 needs a unit: a length, e.g. 2 m" \
           "height=1m:standoff.height: 1 m is outside \[0, 0.05\] m"; do
  if "$vfix" run --plugins "$plugin_dir" --fixture standoff --seconds 0.2 --no-rt \
      --model "surface=$phantom,units=mm" --set "standoff.${set%%:*}" 2> "$work/set.err" >/dev/null; then
    fail "--set standoff.${set%%:*} ran"
  fi
  grep -q "vfix run: ${set#*:}" "$work/set.err" || { cat "$work/set.err" >&2; fail "--set standoff.${set%%:*}"; }
done
say "--set refuses a bare number and a value outside the range"

# 4b. Run it from the guide's script (its paths made this prefix's).
cat > "$work/standoff.vfx" <<EOF
plugins "build-standoff"

model surface = mesh("$phantom", units: mm)

device master = sim_master(trajectory: "circle", centre: (30, 30, 14.5) mm,
                           radius: 8 mm, period: 4 s)

fixture hover = standoff(surface, height: 2 mm, stiffness: 300 N/m)

mode feel = position_following(fixtures: hover)
EOF
"$vfix" check "$work/standoff.vfx" > "$work/check.txt" 2>&1 ||
  { cat "$work/check.txt" >&2; fail "vfix check standoff.vfx"; }
grep -q "hover        standoff" "$work/check.txt" || { cat "$work/check.txt" >&2; fail "check summary"; }
"$vfix" run "$work/standoff.vfx" --seconds 0.2 --json --no-rt > "$work/script-run.json" ||
  fail "vfix run standoff.vfx"
grep -q '"ticks"' "$work/script-run.json" || fail "no ticks in the script run's report"
# The guide's three mistakes, each refused at its place.
sed 's/height: 2 mm/height: 2/' "$work/standoff.vfx" > "$work/bad1.vfx"
sed 's/height: 2 mm/heigth: 2 mm/' "$work/standoff.vfx" > "$work/bad2.vfx"
sed 's/height: 2 mm/height: 9 cm/' "$work/standoff.vfx" > "$work/bad3.vfx"
for n in 1 2 3; do
  if "$vfix" check "$work/bad$n.vfx" > "$work/bad$n.txt" 2>&1; then fail "bad$n.vfx passed vfix check"; fi
done
grep -q "bad1.vfx:8:43: error: 2 needs a unit: a length, e.g. 2 m" "$work/bad1.txt" ||
  { cat "$work/bad1.txt" >&2; fail "bare number message"; }
grep -q "did you mean 'height'?" "$work/bad2.txt" || { cat "$work/bad2.txt" >&2; fail "did-you-mean"; }
grep -q "bad3.vfx:8:43: error: .*outside" "$work/bad3.txt" || { cat "$work/bad3.txt" >&2; fail "range"; }
say "the guide's script runs standoff, and its three mistakes are refused"

# 5. Validate it.
"$vfix" conform --json "$plugin_dir/standoff.so" > "$work/conform.json" ||
  { cat "$work/conform.json" >&2; fail "vfix conform failed standoff"; }
say "vfix conform passes standoff"
echo "the plugin guide's example builds out of tree against the installed vfix and runs"
