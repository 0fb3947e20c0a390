ho2_add_plugin(limited_switches SOURCES limited_switches_inference.cpp register_limited_switches.cpp LIBS ho2::options
               CONFORMANCE "default" "max_switches=0")
ho2_add_test(NAME limited_switches_tests SOURCES tests/test_limited_switches.cpp limited_switches_inference.cpp LIBS ho2::options ho2::conformance)
