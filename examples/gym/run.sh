#!/usr/bin/env bash
# Gym locomotion learning curves (HO2 paper, appendix B.1, Figure 14): MPO
# (`gaussian`), RHPO (`mixture`), HO2 (`options`) and HO2 with limited switches on
# the MuJoCo gym bodies, each from its own config file configs/gym_<task>_<algo>.toml,
# then `ho2 plot` draws one figure per task and prints the table of returns.
#   ENV_STEPS=300000 SEEDS=1 TASKS="hopper halfcheetah" ALGOS="mpo rhpo ho2" examples/gym/run.sh
# ENV_STEPS  environment steps per run (default: each config's runner.env_steps)
# SEEDS      seeds per task and algorithm (default 1)
# TASKS      gym bodies (default "hopper halfcheetah walker2d ant")
# ALGOS      algorithms (default "mpo rhpo ho2 ho2_limited_switches")
# SETS       further overrides for every run (resumed ones too), space-separated
#            section.key=value (e.g. SETS="runner.learner_steps_per_env_step=0.125")
# AT         x values of the table (default 100000,300000,1000000)
# OUT        the folder of the runs (default runs/gym); an existing one is continued:
#            a finished run is not trained again, an unfinished one resumes from its
#            newest checkpoint, one without a checkpoint starts over
# HO2        the ho2 program (default: ./ho2.sh build, then build/bin/ho2)
set -euo pipefail
cd "$(dirname "$0")/../.."
source examples/lib/runs.sh
tasks=${TASKS:-hopper halfcheetah walker2d ant}
algos=${ALGOS:-mpo rhpo ho2 ho2_limited_switches}
at=${AT:-100000,300000,1000000}
out=${OUT:-runs/gym}
if [ -z "${HO2:-}" ]; then
  ./ho2.sh build
  HO2=build/bin/ho2
fi

for task in $tasks; do
  runs=()
  for algo in $algos; do
    config=configs/gym_${task}_${algo}.toml
    [ -f "$config" ] || { echo "examples/gym: no $config, skipped" >&2; continue; }
    train_seeds "$config" "$out/$task/$algo"
  done
  [ ${#runs[@]} -gt 0 ] || continue
  "$HO2" plot "${runs[@]}" --out "$out/$task.svg" --title "$task"
  "$HO2" plot "${runs[@]}" --table --at "$at" | tee "$out/$task.md"
done
