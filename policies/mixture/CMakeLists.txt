ho2_add_plugin(mixture SOURCES mixture_policy.cpp register_mixture.cpp LIBS ho2::options CONFORMANCE "default" "multi_task_heads=true")
ho2_add_test(NAME mixture_policy_tests SOURCES tests/test_mixture.cpp mixture_policy.cpp LIBS ho2::options ho2::conformance)
