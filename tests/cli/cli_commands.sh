#!/usr/bin/env bash
# `ho2 check` on a misspelled key exits 2 naming line, column and the suggestion;
# names only the built simulator knows (observation groups, runner.tasks) are checked
# by `ho2 check` at their place, and `ho2 train` stops on them before any run folder;
# a replay larger than the memory is refused naming the capacity that fits;
# `ho2 plugins` lists the point mass and the template plugins; usage errors exit 2;
# a broken plugin file exits 1 with a typed message; `describe` shows settings.
set -uo pipefail
ho2=$1
src=$2
tmp=$(mktemp -d)
fail() { echo "FAIL: $*"; exit 1; }

sed 's/^seed = 1$/sed = 1/' "$src/configs/pointmass.toml" > "$tmp/misspelled.toml"
out=$("$ho2" check "$tmp/misspelled.toml" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "check on a misspelled key exited $rc, expected 2"
line=$(grep -n '^sed = 1$' "$tmp/misspelled.toml" | cut -d: -f1)
echo "$out" | grep -q "misspelled.toml:$line:1: experiment.sed: unknown setting (did you mean 'seed'?)" ||
  fail "check did not name line, column and suggestion: $out"

"$ho2" check -q "$src/configs/pointmass.toml" || fail "check on a valid file failed"

sed 's/^num_options = 3$/num_options = 3\noption_groups = ["proprio", "targes"]/' "$src/configs/pointmass.toml" > "$tmp/groups.toml"
echo 'tasks = ["target_1", "target_7"]' >> "$tmp/groups.toml"
out=$("$ho2" check -q "$tmp/groups.toml" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "check on an unknown observation group exited $rc, expected 2: $out"
line=$(grep -n '^option_groups' "$tmp/groups.toml" | cut -d: -f1)
echo "$out" | grep -q "groups.toml:$line:17: policy.option_groups: 'targes' is not an observation group of simulator 'pointmass' (proprio, targets, task) (did you mean 'targets'?)" ||
  fail "check did not place the unknown group: $out"
line=$(grep -n '^tasks' "$tmp/groups.toml" | cut -d: -f1)
echo "$out" | grep -q "groups.toml:$line:9: runner.tasks: 'target_7' is not a task of simulator 'pointmass'" ||
  fail "check did not place the unknown task: $out"
echo "$out" | grep -q "2 errors" || fail "check did not report both errors: $out"
"$ho2" check -q --schema-only "$tmp/groups.toml" || fail "--schema-only judged the simulator's names"
out=$("$ho2" train "$tmp/groups.toml" --out "$tmp/run" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "train on an unknown observation group exited $rc, expected 2: $out"
[ ! -e "$tmp/run" ] || fail "train created the run folder of an experiment that does not build"

# A replay that cannot fit in memory is refused before any run folder, naming the
# largest capacity that fits (1e9 slots of a pointmass transition exceed 100 GB).
out=$("$ho2" train "$src/configs/pointmass.toml" --set runner.replay_capacity=1000000000 --out "$tmp/huge" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "train with a replay larger than memory exited $rc, expected 2: $out"
echo "$out" | grep -q "runner.replay_capacity: 1000000000 slots of [0-9]* bytes need .* the largest capacity that fits is [0-9]*" ||
  fail "the replay capacity refusal does not say what fits: $out"
[ ! -e "$tmp/huge/metrics.csv" ] || fail "train started a run whose replay does not fit"

out=$("$ho2" plugins 2>&1) || fail "plugins failed: $out"
for p in pointmass template_simulator template_policy template_inference template_optimizer; do
  echo "$out" | grep -q " $p " || fail "plugins does not list $p"
done

"$ho2" > /dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || fail "no subcommand exited $rc, expected 2"
"$ho2" train --no-such-option > /dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || fail "unknown option exited $rc, expected 2"

echo "not a library" > "$tmp/libho2_fake.so"
out=$("$ho2" conformance "$tmp/libho2_fake.so" 2>&1); rc=$?
[ $rc -eq 1 ] || fail "conformance on a non-library exited $rc, expected 1"
echo "$out" | grep -q "not a shared library" || fail "no typed message: $out"

out=$("$ho2" describe pointmas 2>&1); rc=$?
[ $rc -eq 2 ] || fail "describe of an unknown name exited $rc, expected 2"
echo "$out" | grep -q "did you mean 'pointmass'" || fail "describe gave no suggestion: $out"
"$ho2" describe pointmass | grep -q "max_episode_steps" || fail "describe shows no settings"

out=$("$ho2" analyze /nonexistent 2>&1); rc=$?
[ $rc -eq 1 ] || fail "analyze exited $rc, expected 1"
echo "$out" | grep -q "holds none" || fail "analyze does not say it found no checkpoint: $out"
echo "cli commands: all checks passed"
