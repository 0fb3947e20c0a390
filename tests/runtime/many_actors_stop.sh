#!/usr/bin/env bash
# SIGTERM and SIGINT to an async run of 4 actor threads: the run stops cleanly
# (exit 0, "stopped"), its final checkpoint holds the steps it reached, and
# `ho2 train --resume` continues from there to a larger budget, with 2 actors after
# SIGTERM and 6 after SIGINT (a resume may change the actor count).
set -euo pipefail
ho2=$1
config=$2
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT

stop_and_resume() {
  local signal=$1 resumed_actors=$2 run="$root/run-$1"
  "$ho2" train "$config" --out "$run" --set runner.mode=async --set runner.actors=4 \
    --set runner.env_steps=1000000 --set runner.checkpoint_every=1000000 --set runner.log_every=200 \
    > "$run.log" 2>&1 &
  local pid=$!
  for _ in $(seq 1 600); do  # until it has learned a while
    if [ -f "$run/metrics.csv" ] && [ "$(wc -l < "$run/metrics.csv")" -ge 8 ]; then break; fi
    sleep 0.2
  done
  kill "-$signal" "$pid"
  local rc=0
  wait "$pid" || rc=$?
  [ "$rc" -eq 0 ] || { echo "SIG$signal: exit $rc"; cat "$run.log"; exit 1; }
  local stopped
  stopped=$(sed -n 's/^stopped after \([0-9]*\) env steps.*/\1/p' "$run.log")
  [ -n "$stopped" ] || { echo "SIG$signal: no 'stopped after' line"; cat "$run.log"; exit 1; }
  local newest
  newest=$(ls "$run/checkpoints" | sort | tail -1)
  [ "$newest" = "$(printf 'ckpt-%012d.ho2ckpt' "$stopped")" ] ||
    { echo "SIG$signal: stopped at $stopped, newest checkpoint $newest"; exit 1; }
  local target=$((stopped + 1000))
  "$ho2" train --resume "$run" --set runner.env_steps=$target --set runner.actors="$resumed_actors" \
    > "$run.resume.log" 2>&1 ||
    { echo "SIG$signal: resume failed"; cat "$run.resume.log"; exit 1; }
  grep -q "^finished after $target env steps" "$run.resume.log" ||
    { echo "SIG$signal: resume did not reach $target"; cat "$run.resume.log"; exit 1; }
  if [ "$resumed_actors" -ne 4 ]; then
    grep -q "^resume: the checkpoint has 4 actors, this run $resumed_actors" "$run.resume.log" ||
      { echo "SIG$signal: no note of the changed actor count"; cat "$run.resume.log"; exit 1; }
  fi
  echo "SIG$signal: stopped at $stopped env steps, resumed to $target with $resumed_actors actors"
}

stop_and_resume TERM 2
stop_and_resume INT 6
