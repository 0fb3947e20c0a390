#!/bin/bash
# Paired comparison of ho2's flat MPO learner with the PyTorch reference
# (pytorch_mpo_flat.py) on this machine: PAIRS pairs per thread count, each pair one
# `bench_learner mpo_flat_t<T>` run and one PyTorch run back to back (at least 3 s
# of steps each), the order alternating from pair to pair so that a drift in the
# machine's speed favours neither side. Prints every pair's figures and ratio, then
# per thread count the median, minimum and maximum ratio.
#
# Both runs of a pair are pinned to the same CPUs (taskset; pair p at T threads takes
# T consecutive CPUs of the script's affinity list from ((p - 1) * T) on, wrapping, so
# that the pairs go round all of them): a virtual machine's CPUs run at different speeds from minute to minute,
# as their host's other work comes and goes, and a pair split across two of them
# measured that difference (up to 15%) rather than the two implementations.
#
# PyTorch runs with one OpenBLAS thread (its intra-op threads set by the script) and
# with the glibc malloc thresholds libho2 sets for itself (framework/src/allocator.cpp;
# PyTorch's defaults are slower and bimodal, docs/benchmarks.md).
#
# usage: framework/bench/compare_pytorch.sh [BUILD_DIR] [PAIRS] [THREAD_COUNTS]
#        defaults: build 10 "1 2"
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
pairs=${2:-10}
counts=${3:-1 2}
bench="$build/bin/bench_learner"
torch_script="$root/framework/bench/pytorch_mpo_flat.py"
[[ -x $bench ]] || { echo "compare_pytorch: $bench not found (build first)" >&2; exit 1; }
/usr/bin/python3 -c "import torch" 2>/dev/null ||
  { echo "compare_pytorch: needs python3-torch (apt-get install python3-torch libopenblas0-pthread)" >&2; exit 1; }
export GLIBC_TUNABLES="glibc.malloc.trim_threshold=536870912:glibc.malloc.mmap_threshold=33554432"

# The CPUs this script may run on (its affinity, which a container may narrow).
read -r -a cpus < <(/usr/bin/python3 -c 'import os; print(*sorted(os.sched_getaffinity(0)))')
# cpu_list T P: the CPUs of pair P at T threads, comma-separated.
cpu_list() {
  local list="" i
  for ((i = 0; i < $1; ++i)); do list+="${list:+,}${cpus[((($2 - 1) * $1 + i) % ${#cpus[@]})]}"; done
  echo "$list"
}
ho2_rate() { taskset -c "$2" "$bench" "mpo_flat_t$1" | awk -v k="mpo_flat_steps_per_s_t$1" '$1 == k { print $2 }'; }
torch_rate() {
  OPENBLAS_NUM_THREADS=1 taskset -c "$2" /usr/bin/python3 "$torch_script" "$1" |
    awk -v k="pytorch_mpo_flat_steps_per_s_t$1" '$1 == k { print $2 }'
}

for t in $counts; do
  ratios=()
  for ((p = 1; p <= pairs; ++p)); do
    c=$(cpu_list "$t" "$p")
    if ((p % 2)); then h=$(ho2_rate "$t" "$c"); q=$(torch_rate "$t" "$c"); else q=$(torch_rate "$t" "$c"); h=$(ho2_rate "$t" "$c"); fi
    r=$(awk -v h="$h" -v q="$q" 'BEGIN { printf "%.2f", h / q }')
    ratios+=("$r")
    echo "pair_t${t}_${p} cpus $c ho2 $h pytorch $q ratio $r"
  done
  printf '%s\n' "${ratios[@]}" | sort -g | awk -v t="$t" '
    { v[NR] = $1 } END {
      m = NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2
      printf "ratio_t%s_median %.2f\nratio_t%s_min %.2f\nratio_t%s_max %.2f\n", t, m, t, v[1], t, v[NR]
    }'
done
