#!/usr/bin/env bash
# Run in a build folder after a failed ctest of an AddressSanitizer build
# (`./ho2.sh test --sanitize address,undefined` calls it): reruns, once, each failed
# test whose output shows LeakSanitizer's own tracer crashing at exit ("Tracer caught
# signal 11", then "LeakSanitizer has encountered a fatal error"; an open upstream
# fault of the leak scan on loaded machines, google/sanitizers#1353) and no report of
# the sanitizers. Exits 1 without rerunning anything when any failure is of another
# kind, else with the rerun's status.
set -uo pipefail
log=Testing/Temporary/LastTest.log
failed=Testing/Temporary/LastTestsFailed.log
[ -f "$log" ] && [ -f "$failed" ] || exit 1
crashed=()
while IFS=: read -r _ name; do
  # ctest's log gives each test a block that starts "N/M Test: NAME".
  block=$(awk -v t="$name" '$0 ~ "^[0-9]+/[0-9]+ Test: " { f = ($3 == t) } f' "$log")
  grep -q "LeakSanitizer has encountered a fatal error" <<< "$block" || exit 1
  grep -q "ERROR: AddressSanitizer\|ERROR: LeakSanitizer: detected\|runtime error:" <<< "$block" && exit 1
  crashed+=("$(sed 's/[].^$*+?(){}|\\[]/\\&/g' <<< "$name")")
done < "$failed"
[ ${#crashed[@]} -gt 0 ] || exit 1
IFS='|'
echo "rerun_leak_scan_crashes: LeakSanitizer's tracer crashed at exit in ${crashed[*]}; rerunning once"
ctest --output-on-failure -R "^(${crashed[*]})\$"
