# The messages of distributed runs (no MPI needed): layout, round trips, rejections.
ho2_add_test(NAME test_actor_messages SOURCES test_actor_messages.cpp LABELS distributed)

# Runs under mpirun: 1 learner rank + 2 actor ranks, oversubscribed on 2 cores.
if(HO2_MPI AND MPIEXEC_EXECUTABLE)
  # Open MPI refuses root and more ranks than cores without these; other MPIs need neither.
  execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE mpiexec_version ERROR_QUIET)
  set(mpiexec_flags "")
  if(mpiexec_version MATCHES "Open MPI|OpenRTE")
    set(mpiexec_flags "--oversubscribe --allow-run-as-root")
  endif()
  add_test(NAME test_distributed_mpi COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_run.sh $<TARGET_FILE:ho2_cli>
                                             ${PROJECT_SOURCE_DIR} ${MPIEXEC_EXECUTABLE} "${mpiexec_flags}"
                                             ${PROJECT_BINARY_DIR}/tests/faults/test_plugins)
  set_tests_properties(test_distributed_mpi PROPERTIES LABELS distributed TIMEOUT 900)
endif()

# A build without MPI refuses a distributed run, naming the fix, with exit status 2.
if(NOT HO2_MPI)
  add_test(NAME test_distributed_unavailable COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/without_mpi.sh $<TARGET_FILE:ho2_cli>
                                                     ${PROJECT_SOURCE_DIR}/configs/pointmass.toml)
  set_tests_properties(test_distributed_unavailable PROPERTIES LABELS distributed TIMEOUT 60)
endif()
