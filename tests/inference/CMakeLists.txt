# Framework pieces of option inference: option_math, the fused option filter and
# the online option draw.
ho2_add_test(NAME inference_core_tests SOURCES test_option_filter.cpp test_option_math.cpp test_option_sampling.cpp)
