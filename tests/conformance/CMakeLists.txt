# Tests of the Simulator conformance suite; pointmass is compiled in as the
# reference simulator the suite must accept.
ho2_add_test(NAME simulator_conformance_tests
  SOURCES test_simulator_conformance.cpp ${PROJECT_SOURCE_DIR}/simulators/pointmass/pointmass.cpp
  LIBS ho2::tasks ho2::conformance)
if(TARGET simulator_conformance_tests)
  target_include_directories(simulator_conformance_tests PRIVATE ${PROJECT_SOURCE_DIR}/simulators/pointmass)
endif()
