#!/usr/bin/env bash
# Installs the built vfix into a temporary prefix, builds an out-of-tree
# plugin against it with find_package(vfix), and runs the installed vfix
# with that plugin. Arguments: <vfix build dir> <source dir of the plugin>.
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src" -B "$work/plugin-build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/plugin-build" >/dev/null
test -f "$work/plugin-build/point_spring.so"
vfix="$work/prefix/bin/vfix"
# The installed command finds its bundled plugins with no flag.
"$vfix" plugins | grep "sim_master" >/dev/null
"$vfix" plugins | grep "wall" >/dev/null
# And an author's plugin with --plugins.
"$vfix" plugins --plugins "$work/plugin-build" --json | grep '"point_spring"' >/dev/null
"$vfix" run --plugins "$work/plugin-build" --fixture point_spring --seconds 0.2 --json \
  --set point_spring.stiffness=200N/m > "$work/run.json"
grep '"ticks"' "$work/run.json" >/dev/null
echo "out-of-tree plugin built against the installed vfix and ran"
