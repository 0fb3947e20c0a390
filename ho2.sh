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
BUILD_DIR=${HO2_BUILD_DIR:-build}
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
    echo "usage: ./ho2.sh train [CONFIG] [ho2 train options] | ./ho2.sh test [ctest options] | ./ho2.sh build" >&2
    exit 2
    ;;
esac
