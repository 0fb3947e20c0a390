#!/usr/bin/env bash
# The option-analysis pipeline of the HO2 paper's appendix A.1 / Table 2 / Figure 10: trains HO2 on
# MuJoCo goto_targets for every scenario (bodies x information asymmetry x limited
# switches, SEEDS seeds each), then `ho2 analyze --compare` writes the Table 2
# comparison and the Figure 10 rows. The budget is a setting:
#   ENV_STEPS=150000 SEEDS=3 EPISODES=100 BODIES="ball ant" examples/option_analysis/run.sh
# ENV_STEPS  environment steps per run (default 150000)
# SEEDS      seeds per scenario (default 3; the paper used 5)
# EPISODES   evaluation episodes per task the analysis records (default 100, as in paper A.1)
# BODIES     bodies to train (default "ball ant"; "quad" needs configs of its own)
# OUT        the folder of the runs (default runs/option-analysis-<timestamp>)
# HO2        the ho2 program (default: ./ho2.sh build, then build/bin/ho2)
# A run folder that already holds a checkpoint is not trained again, so an
# interrupted pipeline continues where it stopped (OUT=... to reuse one).
set -euo pipefail
cd "$(dirname "$0")/../.."
env_steps=${ENV_STEPS:-150000}
seeds=${SEEDS:-3}
episodes=${EPISODES:-100}
bodies=${BODIES:-ball ant}
out=${OUT:-runs/option-analysis-$(date +%Y%m%d-%H%M%S)}
if [ -z "${HO2:-}" ]; then
  ./ho2.sh build
  HO2=build/bin/ho2
fi

# Information asymmetry is a property of the config (the policy's *_groups lists);
# limited switches swap the inference engine (paper B.1 defaults: 2 per 8 steps).
config_for() {
  case "$1-$2" in
    ball-ia) echo configs/quickstart.toml ;;
    ball-no_ia) echo configs/goto_ball_no_ia.toml ;;
    ant-ia) echo configs/goto_ant.toml ;;
    ant-no_ia) echo configs/goto_ant_no_ia.toml ;;
    *) echo "no config for body $1 ($2)" >&2; exit 2 ;;
  esac
}

runs=()
for switches in regular limited; do
  for body in $bodies; do
    for ia in no_ia ia; do
      for seed in $(seq 0 $((seeds - 1))); do
        run=$out/$body-$ia-$switches-seed$seed
        runs+=("$run")
        if compgen -G "$run/checkpoints/ckpt-*.ho2ckpt" > /dev/null; then continue; fi
        inference=()
        [ "$switches" = limited ] && inference=(--set inference.plugin=limited_switches)
        "$HO2" train "$(config_for "$body" "$ia")" --out "$run" --set experiment.seed="$seed" \
          --set runner.env_steps="$env_steps" --set runner.checkpoint_every="$env_steps" "${inference[@]}"
      done
    done
  done
done
"$HO2" analyze --compare "${runs[@]}" --episodes "$episodes" --out "$out/comparison"
