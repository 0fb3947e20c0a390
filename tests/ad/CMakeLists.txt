# The differentiable core: op and module gradient checks, distributions, Rng,
# optimizer and serialization.
ho2_add_test(NAME ad_tests
  SOURCES test_ops.cpp test_gemm.cpp test_modules.cpp test_distributions.cpp test_rng.cpp test_optim.cpp
  LABELS ad)
