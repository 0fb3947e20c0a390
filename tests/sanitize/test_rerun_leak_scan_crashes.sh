#!/usr/bin/env bash
# rerun_leak_scan_crashes.sh against ctest logs written here: a failure that is only
# LeakSanitizer's tracer crash is rerun (and passes or fails by the rerun), one next
# to a leak report, a sanitizer error or an ordinary failure is not.
#   test_rerun_leak_scan_crashes.sh RERUN_SCRIPT
set -euo pipefail
rerun=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"
mkdir -p Testing/Temporary
fail() { echo "FAIL: $*"; exit 1; }

# Two tests: `crashy.case` whose rerun exits with the status in ./crashy_status.
cat > CTestTestfile.cmake <<CMAKE
add_test([=[crashy.case]=] "/bin/sh" "-c" "exit \$(cat $dir/crashy_status)")
add_test([=[plain]=] "/bin/false")
CMAKE
# A log in ctest's format; $1 is the extra output line of crashy.case.
write_log() {
  cat > Testing/Temporary/LastTest.log <<LOG
1/2 Testing: crashy.case
1/2 Test: crashy.case
Output:
----------------------------------------------------------
checks passed
$1
Tracer caught signal 11: addr=0x0 pc=0x4f5070 sp=0x7efd9a5dad30
==8160==LeakSanitizer has encountered a fatal error.
<end of output>
Test Failed.
2/2 Testing: plain
2/2 Test: plain
Output:
----------------------------------------------------------
<end of output>
Test Failed.
LOG
}
run() { local rc=0; "$rerun" > out.txt 2>&1 || rc=$?; echo "$rc"; }

write_log ""; echo "1:crashy.case" > Testing/Temporary/LastTestsFailed.log; echo 0 > crashy_status
[ "$(run)" -eq 0 ] && grep -q "rerunning once" out.txt || { cat out.txt; fail "the tracer crash alone was not rerun to a pass"; }
grep -q "crashy.case .*Passed" out.txt || { cat out.txt; fail "the rerun did not run crashy.case"; }
write_log ""; echo "1:crashy.case" > Testing/Temporary/LastTestsFailed.log; echo 1 > crashy_status
[ "$(run)" -ne 0 ] && grep -q "rerunning once" out.txt || { cat out.txt; fail "a rerun that fails again passed"; }
write_log ""; printf "1:crashy.case\n2:plain\n" > Testing/Temporary/LastTestsFailed.log
[ "$(run)" -eq 1 ] && ! grep -q "rerunning" out.txt || { cat out.txt; fail "rerun although another test failed otherwise"; }
for finding in "==1==ERROR: LeakSanitizer: detected memory leaks" "==1==ERROR: AddressSanitizer: heap-use-after-free" \
               "x.cpp:3:7: runtime error: signed integer overflow"; do
  write_log "$finding"; echo "1:crashy.case" > Testing/Temporary/LastTestsFailed.log; echo 0 > crashy_status
  [ "$(run)" -eq 1 ] && ! grep -q "rerunning" out.txt || { cat out.txt; fail "rerun next to '$finding'"; }
done
echo "tracer crash alone: rerun (pass and fail by the rerun); next to another failure, a leak, an ASan or a UBSan report: not rerun"
