#!/usr/bin/env bash
# `ho2 check` on a misspelled key exits 2 naming line, column and the suggestion;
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
