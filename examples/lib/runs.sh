# Shell functions the example pipelines share (sourced, not run): train a run unless
# it is finished, resume it when it has a checkpoint, once per seed. They call "$HO2"
# (the ho2 program) and read SEEDS, ENV_STEPS and SETS as the pipelines document them.

# The env_steps of a run's newest metrics row (0 without one).
trained_steps() {
  [ -f "$1/metrics.csv" ] || { echo 0; return; }
  awk -F, 'NR > 1 { s = $1 } END { print s + 0 }' "$1/metrics.csv"
}

# runner.env_steps as `ho2 check` resolves CONFIG with the --set arguments that follow.
budget_of() {
  "$HO2" check "$1" "${@:2}" | awk -F' = ' '/^\[runner\]/ { r = 1; next } /^\[/ { r = 0 } r && $1 == "env_steps" { print $2 }'
}

# train_or_resume CONFIG RUN [--set k=v ...]: nothing when RUN has reached its budget;
# resumes from its newest checkpoint when it has one; otherwise trains it afresh.
train_or_resume() {
  local config=$1 run=$2
  shift 2
  local budget
  budget=$(budget_of "$config" "$@")
  if [ "$(trained_steps "$run")" -ge "$budget" ]; then return; fi
  if compgen -G "$run/checkpoints/ckpt-*.ho2ckpt" > /dev/null; then
    "$HO2" train --resume "$run" "$@"
  else
    rm -rf "$run"
    "$HO2" train "$config" --out "$run" "$@"
  fi
}

# train_seeds CONFIG PREFIX: train_or_resume of PREFIX-seed0 .. PREFIX-seed<SEEDS-1>,
# each with its experiment.seed, ENV_STEPS (when set) and SETS; appends the run
# folders to the caller's array `runs`.
train_seeds() {
  local config=$1 prefix=$2 seed s
  for seed in $(seq 0 $((${SEEDS:-1} - 1))); do
    local sets=(--set experiment.seed="$seed")
    [ -n "${ENV_STEPS:-}" ] && sets+=(--set runner.env_steps="$ENV_STEPS")
    for s in ${SETS:-}; do sets+=(--set "$s"); done
    runs+=("$prefix-seed$seed")
    train_or_resume "$config" "$prefix-seed$seed" "${sets[@]}"
  done
}
