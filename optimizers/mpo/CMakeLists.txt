set(mpo_sources
  mpo_optimizer.cpp
  mpo_settings.cpp
  option_critic.cpp
  dual_variables.cpp
  task_replication.cpp)
list(TRANSFORM mpo_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)

ho2_add_plugin(mpo SOURCES ${mpo_sources} register.cpp LIBS ho2::options)

ho2_add_test(NAME test_mpo_math SOURCES tests/test_mpo_math.cpp tests/test_critic_targets.cpp LIBS ho2::options ho2::conformance)
ho2_add_test(NAME test_mpo_optimizer SOURCES tests/test_mpo_optimizer.cpp ${mpo_sources} LIBS ho2::options ho2::conformance)
ho2_add_test(NAME test_mpo_learning SOURCES tests/test_mpo_learning.cpp ${mpo_sources} LIBS ho2::options ho2::conformance)
# Differential test of the flat step against a double-precision reference: the real
# gaussian head and forward inference compiled in.
ho2_add_test(NAME test_mpo_reference SOURCES tests/test_mpo_reference.cpp ${mpo_sources}
  ${PROJECT_SOURCE_DIR}/policies/gaussian/gaussian_policy.cpp ${PROJECT_SOURCE_DIR}/plugins/forward/forward_inference.cpp
  LIBS ho2::options ho2::conformance)
