# Framework pieces of option inference: option_math, the fused option filter, the
# online option draw and the inference conformance suite.
ho2_add_test(NAME inference_core_tests SOURCES test_option_filter.cpp test_option_math.cpp test_option_sampling.cpp
             test_inference_conformance.cpp LIBS ho2::options ho2::conformance)
