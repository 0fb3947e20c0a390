#!/usr/bin/env bash
# The small pixel task (configs/goto_ball_pixels.toml: the rolling ball, targets seen
# only through a 32x32 camera that rides above the ball) through the whole runtime at
# CI size: 2000 env steps in sync mode learn little, so this checks the pipeline, not the curve
# (docs/vision.md shows the full measured curve). Two runs with one seed write the
# same metrics (images rendered, stored, sampled and learned from deterministically),
# evaluations and checkpoints exist, learner steps ran on image batches with finite
# losses, and `ho2 video` renders the trained policy from the observation camera.
set -uo pipefail
ho2=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
export MESA_SHADER_CACHE_DISABLE=true

train() {
  "$ho2" train "$src/configs/goto_ball_pixels.toml" --out "$1" --set runner.mode=sync --set runner.env_steps=2000 \
    --set runner.min_replay=800 --set runner.batch_size=16 --set runner.eval_every=1000 --set runner.eval_episodes=2 \
    --set runner.log_every=500 --set runner.checkpoint_every=1000 --set runner.replay_capacity=5000 > "$1.log" 2>&1 ||
    { cat "$1.log"; fail "training $1 failed"; }
}
train "$tmp/a"
train "$tmp/b"

csv="$tmp/a/metrics.csv"
column() { head -1 "$csv" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1; }
learner=$(column learner_steps); eval=$(column eval_return_mean); loss=$(column critic_loss)
last=$(tail -1 "$csv")
[ "$(echo "$last" | cut -d, -f"$learner")" -ge 250 ] || fail "fewer than 250 learner steps: $last"
evals=$(awk -F, -v c="$eval" 'NR > 1 && $c != ""' "$csv" | wc -l)
[ "$evals" -ge 2 ] || fail "$evals evaluation rows, expected 2"
awk -F, -v c="$loss" 'NR > 1 && $c != "" && ($c == "nan" || $c == "inf" || $c == "-nan") { exit 1 }' "$csv" ||
  fail "a non-finite critic loss"
ls "$tmp/a/checkpoints" | grep -q '000000002000' || fail "no final checkpoint"

# Wall-clock columns aside, the two runs agree to the last digit.
timing="$(column wall_s),$(column env_steps_per_s),$(column learner_steps_per_s)"
cmp -s <(cut -d, --complement -f"$timing" "$csv") <(cut -d, --complement -f"$timing" "$tmp/b/metrics.csv") ||
  fail "two runs with one seed wrote different metrics: $(diff <(cut -d, --complement -f"$timing" "$csv") <(cut -d, --complement -f"$timing" "$tmp/b/metrics.csv") | head -5)"

"$ho2" video "$tmp/a" --camera ego --size 32x32 --episodes 1 --out "$tmp/frames" > "$tmp/video.log" 2>&1 ||
  { cat "$tmp/video.log"; fail "video of the pixel run failed"; }
grep -q "from camera 'ego'" "$tmp/video.log" || fail "video did not use the ego camera: $(cat "$tmp/video.log")"
echo "pixel pipeline: $(echo "$last" | cut -d, -f"$learner") learner steps on image batches, $evals evaluations, deterministic"
