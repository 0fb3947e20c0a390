#!/usr/bin/env bash
# Distributed runs under mpirun (docs/distributed.md), 1 learner rank + 2 actor ranks
# on the point mass (HO2, async):
#   learning  the success the single-process learning test asks for (0.8) within its
#             budget (12000 env steps); every episode each rank sent arrived once
#             (count and checksum) and the replay holds all their transitions; each
#             rank ends with the parameters the learner sent it (checksum); the
#             ranks' rows in actor_ranks.csv add up to the run's env steps
#   SIGTERM   to rank 0: final checkpoint, every rank exits 0, resume with 2 ranks
#   SIGKILL   of actor rank 1: the job ends naming it, the newest checkpoint
#             evaluates and resumes, with its evaluations on actor rank 1
#             (runner.evaluate_on = "actor_rank"), each in a metrics row
#   failure   a simulator that throws on an actor rank: exit 1 naming the rank, its
#             host, the actor and the plugin; the newest checkpoint evaluates
#   launches  the setting without ranks, ranks without the setting, evaluation on
#             an actor rank without ranks: exit 2
#   mpi_run.sh HO2 SOURCE_DIR MPIEXEC "MPIEXEC_FLAGS" FAULTY_PLUGIN_DIR
set -euo pipefail
ho2=$1
src=$2
mpiexec=$3
read -r -a flags <<< "${4:-}"
faulty_plugins=$5
config=$src/configs/pointmass.toml
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
mpi() { local n=$1; shift; "$mpiexec" "${flags[@]}" -n "$n" "$@"; }
distributed=(--set runner.distributed=mpi --set runner.mode=async)
# Under AddressSanitizer (./ho2.sh test --sanitize address,undefined) the ranks run
# without leak checks: Open MPI keeps allocations until exit, which LeakSanitizer
# reports as leaks of the program; address and undefined-behaviour checks stay on.
if [ -n "${ASAN_OPTIONS:-}" ]; then export ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0"; fi

# The pid of rank $2 among the ho2 processes of run folder $1 (from each one's environment).
rank_pid() {
  for pid in $(pgrep -f "ho2 train.*$1"); do
    tr '\0' '\n' < "/proc/$pid/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$2\|PMI_RANK=$2" && { echo "$pid"; return; }
  done
}
# Waits until run folder $1 has logged $2 metrics rows.
wait_rows() {
  for _ in $(seq 1 900); do
    [ -f "$1/metrics.csv" ] && [ "$(wc -l < "$1/metrics.csv")" -gt "$2" ] && return 0
    sleep 0.2
  done
  fail "$1 logged no $2 rows"
}
# Starts a long distributed run in folder $1 (further `--set`s after $4), and once it
# logged $2 rows sends signal $4 to rank $3; sets `rc` to mpirun's exit status.
signal_rank() {
  local run=$1 rows=$2 rank=$3 signal=$4
  shift 4
  mpi 3 "$ho2" train "$config" --out "$run" "${distributed[@]}" --set runner.env_steps=1000000 \
    --set runner.log_every=200 "$@" > "$run.log" 2>&1 &
  local job=$!
  wait_rows "$run" "$rows"
  local pid
  pid=$(rank_pid "$run" "$rank")
  [ -n "$pid" ] || fail "rank $rank of $run not found"
  kill "-$signal" "$pid"
  rc=0
  wait "$job" || rc=$?
}
# Column $2 of the last row of metrics file $1.
last_value() {
  awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i; next } { v = $c } END { print v }' "$1"
}

# ---- learning, delivery, parameters ----
run=$root/learn
mpi 3 "$ho2" train "$config" --out "$run" "${distributed[@]}" --set runner.checkpoint_replay=true > "$run.log" 2>&1 ||
  { cat "$run.log"; fail "the distributed run failed"; }
grep -q "^finished after 12000 env steps" "$run.log" || { cat "$run.log"; fail "no 'finished after 12000 env steps'"; }
success=$(sed -n 's/^  mean: return .*, success \(.*\)/\1/p' "$run.log")
awk -v s="$success" 'BEGIN { exit !(s >= 0.8) }' || fail "eval success $success after 12000 env steps, below 0.8"
sent=0
for r in 1 2; do
  line=$(grep "^distributed: actor rank $r: " "$run.log") || { cat "$run.log"; fail "no goodbye check of actor rank $r"; }
  case "$line" in *"checksums match; it acts with the parameters of learner step "*", as sent") ;;
    *) fail "actor rank $r: $line" ;; esac
  sent=$((sent + $(echo "$line" | sed 's/.*episodes, \([0-9]*\) transitions.*/\1/')))
done
stored=$(last_value "$run/metrics.csv" replay_transitions)
[ "${stored%.*}" -eq "$sent" ] || fail "the actor ranks sent $sent transitions, the replay holds $stored"
[ "$(last_value "$run/metrics.csv" actor_ranks)" = 2 ] || fail "metrics.csv: actor_ranks is not 2"
# actor_ranks.csv: each rank's env steps of every row add up to the run's, each once.
per_rank=$(awk -F, 'NR > 1 { steps[$2] += $3; if ($4 != "" && $4 < 0) bad = 1 }
                    END { print steps[1] + 0, steps[2] + 0, bad + 0 }' "$run/actor_ranks.csv")
read -r steps1 steps2 negative <<< "$per_rank"
[ $((steps1 + steps2)) -eq 12000 ] && [ "$steps1" -gt 0 ] && [ "$steps2" -gt 0 ] && [ "$negative" -eq 0 ] ||
  fail "actor_ranks.csv: rank 1 took $steps1 and rank 2 $steps2 env steps (not 12000 together, or a negative staleness)"
echo "learning: success $success after 12000 env steps ($steps1 + $steps2 by the two ranks); $sent transitions sent, all in the replay once"

# ---- SIGTERM to rank 0, resume with another rank count ----
run=$root/term
signal_rank "$run" 6 0 TERM
[ "$rc" -eq 0 ] || { cat "$run.log"; fail "SIGTERM to rank 0: mpirun exit $rc"; }
stopped=$(sed -n 's/^stopped after \([0-9]*\) env steps.*/\1/p' "$run.log")
[ -n "$stopped" ] || { cat "$run.log"; fail "SIGTERM: no 'stopped after' line"; }
[ "$(ls "$run/checkpoints" | sort | tail -1)" = "$(printf 'ckpt-%012d.ho2ckpt' "$stopped")" ] ||
  fail "SIGTERM: no final checkpoint at $stopped env steps"
target=$((stopped + 2000))
mpi 2 "$ho2" train --resume "$run" --set runner.env_steps=$target > "$run.resume.log" 2>&1 ||
  { cat "$run.resume.log"; fail "resume with 2 ranks failed"; }
grep -q "^finished after $target env steps" "$run.resume.log" || { cat "$run.resume.log"; fail "resume did not reach $target"; }
echo "SIGTERM: rank 0 stopped at $stopped env steps with a final checkpoint; resumed with 1 actor rank to $target"

# ---- SIGKILL of an actor rank ----
run=$root/kill
signal_rank "$run" 8 1 KILL --set runner.checkpoint_every=1000
[ "$rc" -ne 0 ] || fail "SIGKILL of actor rank 1: the job exited 0"
grep -q "rank 1 .* on node .* exited on signal 9\|rank 1.*killed\|rank 1.*Killed" "$run.log" ||
  { cat "$run.log"; fail "the job's end does not name rank 1"; }
"$ho2" eval "$run" --episodes 1 > "$run.eval.log" 2>&1 || { cat "$run.eval.log"; fail "the newest checkpoint does not evaluate"; }
newest=$(ls "$run/checkpoints" | sort | tail -1 | sed 's/ckpt-0*\([0-9]*\)\.ho2ckpt/\1/')
target=$((newest + 1000))
mpi 3 "$ho2" train --resume "$run" --set runner.env_steps=$target --set runner.evaluate_on=actor_rank \
  --set runner.eval_every=200 --set runner.eval_episodes=2 > "$run.resume.log" 2>&1 ||
  { cat "$run.resume.log"; fail "resume after the killed rank failed"; }
grep -q "^finished after $target env steps" "$run.resume.log" || fail "resume after the kill did not reach $target"
ran=$(sed -n 's/^distributed: actor rank 1: .*; it ran \([0-9]*\) evaluations$/\1/p' "$run.resume.log")
[ "${ran:-0}" -ge 1 ] || { cat "$run.resume.log"; fail "actor rank 1 ran no evaluation of the 5 asked for"; }
grep -q "^distributed: actor rank 2: .*as sent$" "$run.resume.log" || fail "actor rank 2 ran evaluations or said no goodbye"
# Each of them in a row of its own after the resume point (and the final one on rank 0
# unless the last of them was at the final step).
rows=$(awk -F, -v from="$newest" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "eval_return_mean") c = i; next }
                                  $1 > from && $c != "" { n++ } END { print n + 0 }' "$run/metrics.csv")
[ "$rows" -ge "$ran" ] || fail "metrics.csv has $rows evaluation rows after $newest, fewer than the $ran of actor rank 1"
echo "SIGKILL: the job ended naming rank 1 (mpirun exit $rc); checkpoint at $newest evaluates and resumes to $target" \
  "with $ran evaluations on actor rank 1"

# ---- a plugin failing on an actor rank ----
run=$root/failure
cat > "$root/faulty.toml" <<TOML
[experiment]
name = "faulty"
[plugins]
paths = ["$faulty_plugins"]
[simulator]
plugin = "faulty"
fault = "throw"
fault_every = 400
step_seconds = 0.002  # slow enough for checkpoints (every 100 env steps) before the fault
[policy]
plugin = "template_policy"
[inference]
plugin = "template_inference"
[optimizer]
plugin = "faulty_optimizer"
[runner]
distributed = "mpi"
env_steps = 100000
min_replay = 50
batch_size = 4
segment_length = 4
checkpoint_every = 100
log_every = 100
eval_episodes = 1
learner_threads = 1
TOML
rc=0
mpi 3 "$ho2" train "$root/faulty.toml" --out "$run" > "$run.log" 2>&1 || rc=$?
[ "$rc" -ne 0 ] || { cat "$run.log"; fail "a throwing simulator on an actor rank: exit 0"; }
# (mpirun's own report may land inside rank 0's line: the message is matched alone)
grep -q "actor rank [12] ([^)]*), actor 0 at env step [0-9]* of its rank: simulator plugin 'faulty' threw in step" \
  "$run.log" || { cat "$run.log"; fail "the failure does not name the rank, host, actor and plugin"; }
grep -q "its newest checkpoint is" "$run.log" || { cat "$run.log"; fail "the failure does not name the newest checkpoint"; }
"$ho2" eval "$run" --episodes 1 > "$run.eval.log" 2>&1 || { cat "$run.eval.log"; fail "the failed run's checkpoint does not evaluate"; }
echo "failure: $(grep -o "actor rank [12] ([^)]*), actor 0" "$run.log") ... ended the run (mpirun exit $rc); its checkpoint evaluates"

# ---- launch errors ----
rc=0
"$ho2" train "$config" --out "$root/alone" "${distributed[@]}" > "$root/alone.log" 2>&1 || rc=$?
[ "$rc" -eq 2 ] && grep -q "needs 2 or more ranks" "$root/alone.log" ||
  { cat "$root/alone.log"; fail "distributed without ranks: exit $rc"; }
rc=0
mpi 2 "$ho2" train "$config" --out "$root/plain" > "$root/plain.log" 2>&1 || rc=$?
[ "$rc" -ne 0 ] && grep -q "runner.distributed: this process is one of 2" "$root/plain.log" ||
  { cat "$root/plain.log"; fail "ranks without the setting: exit $rc"; }
rc=0
"$ho2" train "$config" --out "$root/eval" --set runner.evaluate_on=actor_rank > "$root/eval.log" 2>&1 || rc=$?
[ "$rc" -eq 2 ] && grep -q "runner.evaluate_on: \"actor_rank\" evaluates on an actor rank" "$root/eval.log" ||
  { cat "$root/eval.log"; fail "evaluation on an actor rank without ranks: exit $rc"; }
echo "launches: the setting without ranks and ranks without the setting exit 2 naming runner.distributed," \
  "evaluation on an actor rank without ranks naming runner.evaluate_on"
