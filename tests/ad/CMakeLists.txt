# The differentiable core: op and module gradient checks, distributions, Rng,
# optimizer and serialization.
ho2_add_test(NAME ad_tests
  SOURCES test_ops.cpp test_conv.cpp test_gemm.cpp test_modules.cpp test_distributions.cpp test_rng.cpp test_optim.cpp
  LABELS ad)

# The same tests on each kernel set below the CPU's best (HO2_KERNELS, ho2/ad/gemm.hpp);
# skipped on a CPU without AVX2 + FMA. And HO2_KERNELS as `ho2 --version` reports it.
if(HO2_BUILD_TESTS)
  foreach(kernels eigen avx2)
    add_test(NAME ad_tests_${kernels} COMMAND ad_tests)
    set_tests_properties(ad_tests_${kernels} PROPERTIES ENVIRONMENT HO2_KERNELS=${kernels} LABELS ad
                                                        SKIP_REGULAR_EXPRESSION "this CPU lacks")
  endforeach()
  add_test(NAME gemm_kernels_forced COMMAND ho2_cli --version)
  set_tests_properties(gemm_kernels_forced PROPERTIES ENVIRONMENT HO2_KERNELS=eigen
                                                      PASS_REGULAR_EXPRESSION "kernels: eigen \\(HO2_KERNELS\\)")
  add_test(NAME gemm_kernels_unknown COMMAND ho2_cli --version)
  set_tests_properties(gemm_kernels_unknown PROPERTIES ENVIRONMENT HO2_KERNELS=sse9
                                                       PASS_REGULAR_EXPRESSION "HO2_KERNELS=sse9: unknown kernels")
endif()
