#!/usr/bin/env bash
# vfix's one entry point for people and CI.
#   ./build.sh demo   build (Release) and run the default simulated scene for 12 s
#   ./build.sh test   build and run the whole test suite (Release, then the
#                     ASan+UBSan preset, then the TSan preset on the concurrency tests)
#   ./build.sh deps   only install the Debian packages that are missing
# Every dependency is a Debian 12 package; missing ones are installed with apt-get.
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(
  cmake ninja-build g++ clang pkg-config
  libeigen3-dev libcgal-dev libembree-dev libnlopt-cxx-dev
  libgtest-dev libgmock-dev libbenchmark-dev
)

ensure_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then return 0; fi
  echo "build.sh: installing missing Debian packages: ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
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

cmd=${1:-demo}
case "$cmd" in
  deps)
    ensure_packages
    ;;
  demo)
    ensure_packages
    build release
    # The default scene, the paper's model-mediated telemanipulation: the
    # operator strokes across the ablation path on the a-priori phantom;
    # curve following (which carries surface following in its normal axis,
    # as the paper's Fig. 6) holds the tool on the path within 2 mm of it,
    # surface following elsewhere. The slave follows in hybrid motion/force
    # control at 0.7 N on the "real" tissue: the phantom deformed by the
    # simulator's known deformation (docs/simulator.md), a few mm off the
    # model the master feels. After 6 s the slave scans a raster on its own.
    exec build/release/bin/vfix run --seconds 12 \
      --model surface=assets/phantom.stl,units=mm \
      --curve curve=assets/ablation-path.csv,units=mm,on=surface \
      --model tissue=assets/phantom-deformed.ply,units=mm \
      --fixture curve_following --fixture surface_following --combine priority \
      --behavior model_mediated --behavior autonomous_scan --switch 6=autonomous_scan \
      --set model_mediated.surface=surface --set autonomous_scan.surface=surface \
      --set autonomous_scan.width=4mm --set autonomous_scan.height=2mm \
      --set sim_master.trajectory=line --set "sim_master.point_a=(10,31,13.5)mm" \
      --set "sim_master.point_b=(50,29,13.5)mm" --set sim_master.period=8s \
      --set "sim_slave.initial_position=(10,31,20)mm" --set sim_slave.environment=tissue
    ;;
  test)
    ensure_packages
    start=$(date +%s)
    build release
    ctest --preset release
    build debug
    ctest --preset debug
    build tsan vfix_tsan_targets
    ctest --preset tsan
    echo "build.sh: whole suite passed in $(( $(date +%s) - start )) s"
    ;;
  *)
    echo "usage: ./build.sh demo | test | deps" >&2
    exit 2
    ;;
esac
