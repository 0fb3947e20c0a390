#!/usr/bin/env bash
# A run killed with SIGKILL during training leaves a loadable last checkpoint,
# and `ho2 train --resume` continues from it.
set -euo pipefail
ho2=$1
config=$2
run=$(mktemp -d)/run
"$ho2" train "$config" --out "$run" --set runner.env_steps=1000000 --set runner.checkpoint_every=300 \
  --set runner.mode=async > "$run.log" 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  if compgen -G "$run/checkpoints/ckpt-*.ho2ckpt" > /dev/null; then break; fi
  sleep 0.2
done
sleep 1  # let it write more, so the kill lands in the middle of training
kill -9 "$pid"
wait "$pid" 2>/dev/null || true
ls "$run/checkpoints"
compgen -G "$run/checkpoints/ckpt-*.ho2ckpt" > /dev/null || { echo "no checkpoint was written"; cat "$run.log"; exit 1; }
"$ho2" eval "$run" --episodes 2
"$ho2" train --resume "$run" --set runner.env_steps=2000 --set runner.mode=sync
echo "killed run resumed"
