#!/usr/bin/env bash
# One entry point for set-up, training and testing on Debian 12.
#   ./ho2.sh train [CONFIG] [ho2 train options]   (default configs/quickstart.toml)
#   ./ho2.sh test  [--sanitize address,undefined|thread] [ctest options]
#   ./ho2.sh build [--sanitize address,undefined|thread]
# Installs missing Debian packages (quiet when all are present), configures and
# builds incrementally into build/, then runs the program or the test suite.
# --sanitize builds into build-sanitize-<mode>/ with ASan + UBSan or TSan (every
# finding halts its test); the thread mode runs the runtime and fault tests only.
set -euo pipefail
cd "$(dirname "$0")"
ROOT=$PWD

PACKAGES=(build-essential cmake pkg-config libeigen3-dev libboost-dev libboost-filesystem-dev
          libtomlplusplus-dev nlohmann-json3-dev libcli11-dev doctest-dev libmujoco-dev libbullet-dev
          libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri liblodepng-dev openmpi-bin libopenmpi-dev)
BUILD_DIR=${HO2_BUILD_DIR:-build}
JOBS=${HO2_JOBS:-$(nproc)}
SANITIZE=""

install_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "ho2.sh: installing ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
}

# --sanitize MODE: its own build folder (unless HO2_BUILD_DIR names one) and the
# run-time options that make every report fatal.
use_sanitizer() {
  SANITIZE=$1
  case "$SANITIZE" in
    address,undefined|undefined,address|address|undefined|thread) ;;
    *) echo "ho2.sh: --sanitize expects address,undefined or thread, not '$SANITIZE'" >&2; exit 2 ;;
  esac
  BUILD_DIR=${HO2_BUILD_DIR:-build-sanitize-${SANITIZE//,/-}}
  HO2_CMAKE_ARGS="${HO2_CMAKE_ARGS:-} -DHO2_SANITIZE=$SANITIZE"
  export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:strict_string_checks=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
  export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}
  # libgomp is not built with TSan: one OpenMP thread keeps its barriers out of the reports.
  [ "$SANITIZE" = thread ] && export OMP_NUM_THREADS=1
  return 0
}

build() {
  install_packages
  if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
    cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release ${HO2_CMAKE_ARGS:-}
  fi
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

cmd=${1:-}
[ $# -gt 0 ] && shift
if [ "${1:-}" = --sanitize ]; then
  [ $# -ge 2 ] || { echo "ho2.sh: --sanitize needs a mode (address,undefined or thread)" >&2; exit 2; }
  use_sanitizer "$2"
  shift 2
fi
case "$cmd" in
  train)
    build
    config=configs/quickstart.toml
    if [ $# -gt 0 ] && [[ "$1" != -* ]]; then config=$1; shift; fi
    exec "$BUILD_DIR/bin/ho2" train "$config" "$@"
    ;;
  test)
    build
    cd "$BUILD_DIR"
    export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}  # two cores: idle OpenMP threads must not spin
    [ "$SANITIZE" = thread ] && set -- -L "runtime|faults" "$@"
    if [[ "$SANITIZE" == *address* ]]; then
      # LeakSanitizer's own tracer can crash at exit on a loaded machine: such tests
      # (and only those) get one rerun (tests/sanitize/rerun_leak_scan_crashes.sh).
      ctest --output-on-failure -j "$JOBS" "$@" || "$ROOT/tests/sanitize/rerun_leak_scan_crashes.sh"
      exit
    fi
    exec ctest --output-on-failure -j "$JOBS" "$@"
    ;;
  build)
    build
    ;;
  *)
    echo "usage: ./ho2.sh train [CONFIG] [ho2 train options] | ./ho2.sh test [--sanitize MODE] [ctest options] | ./ho2.sh build [--sanitize MODE]" >&2
    exit 2
    ;;
esac
