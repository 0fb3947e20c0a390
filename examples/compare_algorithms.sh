#!/usr/bin/env bash
# Trains HO2, RHPO and MPO on one task with the same budget and seeds, then prints
# their final evaluation side by side (from each run's metrics.csv).
#   examples/compare_algorithms.sh [ENV_STEPS] [SEEDS]
# Default: the quickstart task (MuJoCo goto_targets, ball), 150000 steps, 1 seed.
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-150000}
seeds=${2:-1}
./ho2.sh build
out=runs/compare-$(date +%Y%m%d-%H%M%S)
for algo in quickstart quickstart_rhpo quickstart_mpo; do
  for seed in $(seq 0 $((seeds - 1))); do
    build/bin/ho2 train configs/$algo.toml --out "$out/$algo-seed$seed" \
      --set runner.env_steps="$steps" --set experiment.seed="$seed"
  done
done
printf '\n%-20s %-6s %-12s %-12s\n' config seed eval_return eval_success
for run in "$out"/*; do
  # The last row that carries an evaluation.
  awk -F, -v name="$(basename "$run")" '
    NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    $col["eval_return_mean"] != "" { r = $col["eval_return_mean"]; s = $col["eval_success_mean"] }
    END { split(name, p, "-seed"); printf "%-20s %-6s %-12.3f %-12.3f\n", p[1], p[2], r, s }' "$run/metrics.csv"
done
