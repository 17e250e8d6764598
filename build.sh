#!/usr/bin/env bash
# vfix's one entry point for people and CI.
#   ./build.sh demo   build (Release) and run the default simulated scene (scripts/demo.vfx)
#   ./build.sh test   build and run the whole test suite (Release, then the
#                     ASan+UBSan preset, then the TSan preset on the concurrency tests)
#   ./build.sh deps   only install the Debian packages that are missing
# Every dependency is a Debian 12 package; missing ones are installed with apt-get.
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(
  cmake ninja-build g++ clang pkg-config ccache
  libeigen3-dev libcgal-dev libembree-dev libnlopt-cxx-dev
  zlib1g-dev libpng-dev nlohmann-json3-dev libboost-dev libmeshoptimizer-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-rosbag
  libroscpp-dev libgeometry-msgs-dev libstd-msgs-dev libsensor-msgs-dev python3-rosmaster python3-genmsg
)

# Packages wanted for a command, installed only when no package on the
# machine provides that command: NodeSource's nodejs bundles npm and
# conflicts with Debian's npm package, so the test is the command, not the
# package name. The browser is for the view page's test (tests/view).
COMMAND_PACKAGES=(
  "npm:nodejs npm"
  "chromium-headless-shell|chromium:chromium-headless-shell"
)

ensure_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  local entry cmds found c _pkgs
  for entry in "${COMMAND_PACKAGES[@]}"; do
    cmds=${entry%%:*}; found=0
    for c in ${cmds//|/ }; do command -v "$c" >/dev/null && found=1; done
    if [ $found -eq 0 ]; then read -r -a _pkgs <<<"${entry#*:}"; missing+=("${_pkgs[@]}"); fi
  done
  if [ ${#missing[@]} -eq 0 ]; then return 0; fi
  echo "build.sh: installing missing Debian packages: ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# The view page's JavaScript libraries (three.js, uPlot) from the npm
# registry, pinned by engine/view/web/package-lock.json; only when
# node_modules is missing or older than the lockfile, so that repeated
# builds do not touch the network.
WEB_DIR=engine/view/web
ensure_web() {
  if [ -f "$WEB_DIR/node_modules/.package-lock.json" ] &&
     [ ! "$WEB_DIR/package-lock.json" -nt "$WEB_DIR/node_modules/.package-lock.json" ]; then
    return 0
  fi
  echo "build.sh: installing the view page's libraries (npm ci in $WEB_DIR)"
  (cd "$WEB_DIR" && npm ci --no-audit --no-fund --ignore-scripts)
}

build() {  # build <preset> [targets...]
  local preset=$1; shift
  cmake --preset "$preset" >/dev/null
  if [ $# -gt 0 ]; then
    cmake --build --preset "$preset" --target "$@"
  else
    cmake --build --preset "$preset"
  fi
}

# phase <name> <command...>: run it and note how long it took; the test
# command prints every phase's time at the end.
PHASES=""
phase() {
  local name=$1; shift
  local t0; t0=$(date +%s)
  "$@"
  PHASES="${PHASES}
  $(printf '%-18s %5d s' "$name" $(( $(date +%s) - t0 )))"
}

cmd=${1:-demo}
case "$cmd" in
  deps)
    ensure_packages
    ensure_web
    ;;
  demo)
    ensure_packages
    ensure_web
    build release
    # The default scene, scripts/demo.vfx: the paper's model-mediated
    # telemanipulation on simulated devices (curve following on the ablation
    # path, surface following elsewhere, the slave at 0.7 N on the deformed
    # tissue), the coag pedal at 4 s starting an autonomous scan, back to
    # the operator when it is done; it stops itself at 18 s.
    exec build/release/bin/vfix run scripts/demo.vfx
    ;;
  test)
    ensure_packages
    ensure_web
    start=$(date +%s)
    phase "release build" build release
    phase "release tests" ctest --preset release
    phase "asan+ubsan build" build debug
    phase "asan+ubsan tests" ctest --preset debug
    phase "tsan build" build tsan vfix_tsan_targets
    phase "tsan tests" ctest --preset tsan
    echo "build.sh: phase times:${PHASES}"
    echo "build.sh: whole suite passed in $(( $(date +%s) - start )) s"
    ;;
  *)
    echo "usage: ./build.sh demo | test | deps" >&2
    exit 2
    ;;
esac
