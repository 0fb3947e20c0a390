# Framework pieces of the policy heads: OptionNetwork, its settings and the policy
# conformance suite.
ho2_add_test(NAME policy_core_tests SOURCES test_option_network.cpp test_policy_conformance.cpp LIBS ho2::options ho2::conformance)
