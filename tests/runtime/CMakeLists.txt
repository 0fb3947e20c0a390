# Training runtime tests: replay, sync determinism, resume, a killed run, learning.
ho2_add_test(NAME test_replay SOURCES test_replay.cpp LABELS runtime)
ho2_add_test(NAME test_training SOURCES test_training.cpp LABELS runtime TIMEOUT 900)
if(TARGET test_training)
  add_dependencies(test_training pointmass options mixture gaussian forward mpo template ho2_cli)
  # An optimizer declaring a runtime column as its metric, in a folder of its own
  # (never build/plugins/, so discovery of the real plugins is unaffected).
  add_library(clashing_optimizer MODULE plugins/clashing_optimizer.cpp)
  set_target_properties(clashing_optimizer PROPERTIES PREFIX lib OUTPUT_NAME ho2_clashing_optimizer
                                                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/test_plugins
                                                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_libraries(clashing_optimizer PRIVATE ho2_framework)
  add_dependencies(test_training clashing_optimizer)
  target_compile_definitions(test_training PRIVATE HO2_TEST_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_plugins")
endif()

add_test(NAME test_killed_run COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/killed_run.sh $<TARGET_FILE:ho2_cli>
                                      ${PROJECT_SOURCE_DIR}/configs/pointmass.toml)
set_tests_properties(test_killed_run PROPERTIES LABELS runtime TIMEOUT 600)

# The small pixel task at CI size (images from the mujoco plugin through replay, conv
# torsos and video); its learning curve at full size is in docs/vision.md.
if(TARGET mujoco)
  add_test(NAME test_pixel_pipeline COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pixel_pipeline.sh $<TARGET_FILE:ho2_cli>
                                            ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_pixel_pipeline PROPERTIES LABELS runtime TIMEOUT 600)
endif()

ho2_add_test(NAME test_learning SOURCES test_learning.cpp LABELS runtime TIMEOUT 900)
add_dependencies(test_learning pointmass options mixture gaussian forward mpo)

ho2_add_test(NAME test_transfer SOURCES test_transfer.cpp LABELS runtime TIMEOUT 600)
add_dependencies(test_transfer pointmass options forward mpo)

# `ho2 plot` on synthetic run folders: grouping, bands, interpolation, table, errors.
ho2_add_test(NAME test_run_plot SOURCES test_run_plot.cpp LABELS runtime)
if(TARGET test_run_plot)
  target_compile_definitions(test_run_plot PRIVATE HO2_CLI="$<TARGET_FILE:ho2_cli>")
  add_dependencies(test_run_plot ho2_cli)
endif()

# Async with 2 and 4 actor threads: counting, replay, metrics, ratio; signals and resume.
ho2_add_test(NAME test_many_actors SOURCES test_many_actors.cpp LABELS runtime TIMEOUT 900)
if(TARGET test_many_actors)
  add_dependencies(test_many_actors pointmass mujoco options forward mpo)
endif()
add_test(NAME test_many_actors_stop COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/many_actors_stop.sh $<TARGET_FILE:ho2_cli>
                                            ${PROJECT_SOURCE_DIR}/configs/pointmass.toml)
set_tests_properties(test_many_actors_stop PROPERTIES LABELS runtime TIMEOUT 600)

# Observation normalisation: moments, scaling, checkpoint blob, acting, runtime, transfer.
ho2_add_test(NAME test_observation_normalization SOURCES test_observation_normalization.cpp LABELS runtime TIMEOUT 600)
if(TARGET test_observation_normalization)
  add_dependencies(test_observation_normalization pointmass options forward mpo)
endif()
