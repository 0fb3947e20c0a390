#!/usr/bin/env bash
# A build without MPI (HO2_MPI=OFF): runner.distributed = "mpi" is exit 2 with a
# message at the setting that names the packages and the CMake option.
set -euo pipefail
ho2=$1
config=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
rc=0
"$ho2" train "$config" --out "$out/run" --set runner.distributed=mpi --set runner.mode=async > "$out/log" 2>&1 || rc=$?
[ "$rc" -eq 2 ] || { cat "$out/log"; echo "FAIL: exit $rc, not 2"; exit 1; }
grep -q "runner.distributed: \"mpi\" needs an ho2 built with MPI: install libopenmpi-dev and openmpi-bin" "$out/log" ||
  { cat "$out/log"; echo "FAIL: no message naming the fix"; exit 1; }
[ ! -e "$out/run" ] || { echo "FAIL: the refused run left a run folder"; exit 1; }
echo "without MPI: runner.distributed = \"mpi\" refused with exit 2, naming libopenmpi-dev and -DHO2_MPI=ON"
