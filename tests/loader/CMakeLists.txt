# Loader and config tests, with small deliberately broken plugins built here (into
# this folder, never into build/plugins/, so discovery of real plugins is unaffected).
set(test_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/test_plugins)

function(loader_test_plugin name)
  add_library(${name} MODULE plugins/${name}.cpp)
  set_target_properties(${name} PROPERTIES PREFIX lib OUTPUT_NAME ho2_${name}
                                           LIBRARY_OUTPUT_DIRECTORY ${test_plugin_dir}/${name}
                                           CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_libraries(${name} PRIVATE ho2_framework)
endfunction()

set(broken_plugins good_sim duplicate_sim abi_mismatch old_abi align16_sim no_manifest throwing_factory
                   missing_factory)
foreach(p ${broken_plugins})
  loader_test_plugin(${p})
endforeach()
# Another Eigen alignment than the framework's (32 with AVX, 64 with AVX-512): the
# build fingerprint check must refuse it.
target_compile_definitions(align16_sim PRIVATE EIGEN_MAX_ALIGN_BYTES=16)

ho2_add_test(NAME test_loader SOURCES test_loader.cpp)
ho2_add_test(NAME test_config SOURCES test_config.cpp)
foreach(t test_loader test_config)
  add_dependencies(${t} ${broken_plugins})
  target_compile_definitions(${t} PRIVATE HO2_TEST_PLUGIN_DIR="${test_plugin_dir}"
                                          HO2_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
endforeach()
# A policy swapped with --set: the real policy heads name where a setting belongs.
add_dependencies(test_config gaussian mixture options)
target_compile_definitions(test_config PRIVATE HO2_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
