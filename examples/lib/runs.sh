# Shell functions the example pipelines share (sourced, not run): train a run unless
# it is finished, resume it when it has a checkpoint. They call "$HO2" (the ho2 program).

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
