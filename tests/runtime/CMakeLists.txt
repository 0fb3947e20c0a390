# Training runtime tests: replay, sync determinism, resume, a killed run, learning.
ho2_add_test(NAME test_replay SOURCES test_replay.cpp LABELS runtime)
ho2_add_test(NAME test_training SOURCES test_training.cpp LABELS runtime TIMEOUT 900)
add_dependencies(test_training pointmass options mixture gaussian forward mpo ho2_cli)

add_test(NAME test_killed_run COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/killed_run.sh $<TARGET_FILE:ho2_cli>
                                      ${PROJECT_SOURCE_DIR}/configs/pointmass.toml)
set_tests_properties(test_killed_run PROPERTIES LABELS runtime TIMEOUT 600)

ho2_add_test(NAME test_learning SOURCES test_learning.cpp LABELS runtime TIMEOUT 900)
add_dependencies(test_learning pointmass options mixture gaussian forward mpo)

ho2_add_test(NAME test_transfer SOURCES test_transfer.cpp LABELS runtime TIMEOUT 600)
add_dependencies(test_transfer pointmass options forward mpo)
