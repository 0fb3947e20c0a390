ho2_add_plugin(gaussian SOURCES gaussian_policy.cpp register_gaussian.cpp LIBS ho2::options)
ho2_add_test(NAME gaussian_policy_tests SOURCES tests/test_gaussian.cpp gaussian_policy.cpp LIBS ho2::options ho2::conformance)
