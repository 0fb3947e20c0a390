#!/usr/bin/env bash
# One entry point for set-up, training and testing on Debian 12.
#   ./ho2.sh train [CONFIG] [ho2 train options]   (default configs/quickstart.toml)
#   ./ho2.sh test  [ctest options]
#   ./ho2.sh build
# Installs missing Debian packages (quiet when all are present), configures and
# builds incrementally into build/, then runs the program or the test suite.
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(build-essential cmake pkg-config libeigen3-dev libboost-dev libboost-filesystem-dev
          libtomlplusplus-dev nlohmann-json3-dev libcli11-dev doctest-dev libmujoco-dev libbullet-dev)
# `test --sanitize LIST` (or HO2_SANITIZE=LIST): the suite built with -fsanitize=LIST
# (address,undefined or thread) in its own folder, build-sanitize-<list>.
SANITIZE=${HO2_SANITIZE:-}
BUILD_DIR=${HO2_BUILD_DIR:-build}
if [ "${1:-}" = test ] && [ "${2:-}" = --sanitize ]; then
  [ $# -ge 3 ] || { echo "ho2.sh: --sanitize needs a list, e.g. address,undefined" >&2; exit 2; }
  SANITIZE=$3
  set -- test "${@:4}"
fi
if [ -n "$SANITIZE" ]; then
  HO2_CMAKE_ARGS="${HO2_CMAKE_ARGS:-} -DHO2_SANITIZE=$SANITIZE"
  BUILD_DIR=${HO2_BUILD_DIR:-build-sanitize-${SANITIZE//,/-}}
  export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:detect_leaks=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
  export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1}
fi
JOBS=${HO2_JOBS:-$(nproc)}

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

build() {
  install_packages
  if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
    cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release ${HO2_CMAKE_ARGS:-}
  fi
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

cmd=${1:-}
[ $# -gt 0 ] && shift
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
    exec ctest --output-on-failure -j "$JOBS" "$@"
    ;;
  build)
    build
    ;;
  *)
    echo "usage: ./ho2.sh train [CONFIG] [ho2 train options] | ./ho2.sh test [--sanitize LIST] [ctest options] | ./ho2.sh build" >&2
    exit 2
    ;;
esac
