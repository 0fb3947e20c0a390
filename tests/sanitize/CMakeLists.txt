# How `./ho2.sh test --sanitize address,undefined` treats LeakSanitizer's own crashes.
add_test(NAME test_rerun_leak_scan_crashes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_rerun_leak_scan_crashes.sh ${CMAKE_CURRENT_SOURCE_DIR}/rerun_leak_scan_crashes.sh)
set_tests_properties(test_rerun_leak_scan_crashes PROPERTIES LABELS sanitize)
