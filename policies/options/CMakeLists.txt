ho2_add_plugin(options SOURCES options_policy.cpp register_options.cpp LIBS ho2::options CONFORMANCE "default" "multi_task_heads=true")
ho2_add_test(NAME options_policy_tests SOURCES tests/test_options.cpp options_policy.cpp LIBS ho2::options ho2::conformance)
