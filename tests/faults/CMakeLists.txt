# Misbehaving plugins and a full disk (docs/reliability.md): a simulator that throws,
# hangs or returns NaN, an optimizer whose loss or parameters turn NaN, that throws or
# hangs, a checkpoint that does not fit. Each ends the run (NaN data from a simulator:
# the episode) with a message naming the plugin, the place and the step, and leaves
# the last checkpoint whole, loadable and finite.
ho2_add_test(NAME test_faults SOURCES test_faults.cpp LABELS faults TIMEOUT 300)
if(TARGET test_faults)
  # The faulty plugins live in a folder of their own (never build/plugins/, so
  # discovery of the real plugins is unaffected).
  add_library(faulty_plugins MODULE plugins/faulty_plugins.cpp)
  set_target_properties(faulty_plugins PROPERTIES PREFIX lib OUTPUT_NAME ho2_faulty
                                                  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/test_plugins
                                                  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_libraries(faulty_plugins PRIVATE ho2_framework)
  add_dependencies(test_faults faulty_plugins template ho2_cli)
  target_compile_definitions(test_faults PRIVATE HO2_TEST_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_plugins"
                                                 HO2_CLI="$<TARGET_FILE:ho2_cli>")
endif()
