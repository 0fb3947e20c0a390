#!/usr/bin/env bash
# Multi-task learning curves (HO2 paper, appendix B.2, Figures 11-12, proprioceptive
# observations): MPO (`gaussian`), RHPO (`mixture`) and HO2 (`options`) on MuJoCo
# ball_in_cup (5 tasks) and stacking (7 tasks) with the paper's Table 4 settings, from
# configs/<domain>_multitask[_mpo|_rhpo].toml, the same env steps and seeds for all;
# then per-task curves (`ho2 plot --per-task`) and the table of per-task returns.
#   ENV_STEPS=300000 SEEDS=1 DOMAINS="ball_in_cup stacking" examples/multitask/run.sh
# ENV_STEPS  environment steps per run (default: each config's runner.env_steps)
# SEEDS      seeds per domain and algorithm (default 1)
# DOMAINS    multi-task domains (default "ball_in_cup stacking")
# ALGOS      algorithms (default "mpo rhpo ho2")
# SETS       further overrides for every run (resumed ones too), space-separated
#            section.key=value (e.g. SETS="runner.time_limit_s=3600")
# OUT        the folder of the runs (default runs/multitask); an existing one is
#            continued: finished runs are not trained again, unfinished ones resume
# HO2        the ho2 program (default: ./ho2.sh build, then build/bin/ho2)
set -euo pipefail
cd "$(dirname "$0")/../.."
source examples/lib/runs.sh
domains=${DOMAINS:-ball_in_cup stacking}
algos=${ALGOS:-mpo rhpo ho2}
out=${OUT:-runs/multitask}
if [ -z "${HO2:-}" ]; then
  ./ho2.sh build
  HO2=build/bin/ho2
fi

config_of() {  # domain algo
  if [ "$2" = ho2 ]; then echo "configs/$1_multitask.toml"; else echo "configs/$1_multitask_$2.toml"; fi
}

for domain in $domains; do
  runs=()
  for algo in $algos; do
    config=$(config_of "$domain" "$algo")
    [ -f "$config" ] || { echo "examples/multitask: no $config, skipped" >&2; continue; }
    train_seeds "$config" "$out/$domain/$algo"
  done
  [ ${#runs[@]} -gt 0 ] || continue
  "$HO2" plot "${runs[@]}" --per-task --out "$out/$domain.svg" --title "$domain"
  "$HO2" plot "${runs[@]}" --per-task --table | tee "$out/$domain.md"
done
