#!/usr/bin/env bash
# Sequential transfer (HO2 paper, appendix B.3): pre-train HO2 on all but the final task, then train
# a new high-level controller on the final task over the pre-trained options, with
# the options fine-tuned and frozen, next to a from-scratch baseline with the same
# final-task budget; prints a table of the final-task results.
#   examples/sequential_transfer/run.sh [PRETRAIN_STEPS] [FINAL_STEPS] [SEED]
# Default: MuJoCo goto_targets with the ball, 100000 pre-training steps on
# target_0/target_1, 30000 steps on target_2 per variant, seed 0.
# Environment: PRETRAIN_CONFIG / FINAL_CONFIG pick another pair of configs, OUT the
# output folder, HO2 the program (default build/bin/ho2, built by ./ho2.sh build).
set -euo pipefail
cd "$(dirname "$0")/../.."
pretrain_steps=${1:-100000}
final_steps=${2:-30000}
seed=${3:-0}
pretrain_config=${PRETRAIN_CONFIG:-configs/transfer_pretrain.toml}
final_config=${FINAL_CONFIG:-configs/transfer_final.toml}
ho2=${HO2:-build/bin/ho2}
[ -n "${HO2:-}" ] || ./ho2.sh build
out=${OUT:-runs/transfer-$(date +%Y%m%d-%H%M%S)}
eval_every=$(( final_steps / 10 > 0 ? final_steps / 10 : 1 ))

"$ho2" train "$pretrain_config" --out "$out/pretrain" \
  --set runner.env_steps="$pretrain_steps" --set experiment.seed="$seed"
final() {  # name, extra --set arguments
  local name=$1; shift
  "$ho2" train "$final_config" --out "$out/$name" --set runner.env_steps="$final_steps" \
    --set runner.eval_every="$eval_every" --set experiment.seed="$seed" "$@"
}
final finetune --set "transfer.from=\"$out/pretrain\"" --set transfer.fine_tune=true
final frozen --set "transfer.from=\"$out/pretrain\"" --set transfer.fine_tune=false
final scratch

# Final-task results of each variant: the last evaluation, and the mean over all
# evaluations of the run (how fast it got there).
printf '\n%-10s %-12s %-13s %-12s %-13s\n' variant final_return final_success mean_return mean_success
for name in finetune frozen scratch; do
  awk -F, -v name="$name" '
    NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    $col["eval_return_mean"] != "" {
      r = $col["eval_return_mean"]; s = $col["eval_success_mean"]; sr += r; ss += s; n++ }
    END { printf "%-10s %-12.2f %-13.3f %-12.2f %-13.3f\n", name, r, s, sr / n, ss / n }' "$out/$name/metrics.csv"
done
echo "runs: $out"
