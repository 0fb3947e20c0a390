# Tests of the Simulator conformance suite; pointmass is compiled in as the
# reference simulator the suite must accept.
ho2_add_test(NAME simulator_conformance_tests
  SOURCES test_simulator_conformance.cpp ${PROJECT_SOURCE_DIR}/simulators/pointmass/pointmass.cpp)
if(TARGET simulator_conformance_tests)
  target_include_directories(simulator_conformance_tests PRIVATE ${PROJECT_SOURCE_DIR}/simulators/pointmass)
endif()
