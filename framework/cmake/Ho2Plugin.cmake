# ho2_add_plugin(<name> SOURCES <files>... [LIBS <targets>...]
#                [CONFORMANCE <case>...] [NO_CONFORMANCE])
#
# Builds the plugin library <name> as a shared module `libho2_<name>.so` (discovery
# loads files named libho2_*.so) with hidden visibility, linked to the framework
# only. The plugins it holds are named by its HO2_REGISTER_* calls, not by <name>:
# one library may register several (plugins/template: template_simulator, ...).
# In the project's own build it lands in build/plugins/ and each
# CONFORMANCE case ("key=value,key=value" setting overrides, or none for the
# defaults) becomes a ctest `conformance.<name>[.<case>]` running `ho2 conformance`
# (which runs the suite of every plugin the library registers); it installs (component
# `plugins`) into <prefix>/lib/ho2/plugins. Out of tree (after find_package(ho2)) it
# builds into the caller's binary folder and installs into the plugin folder of the
# ho2 installation it was found in.
include_guard(GLOBAL)

function(ho2_add_plugin name)
  cmake_parse_arguments(ARG "NO_CONFORMANCE" "" "SOURCES;LIBS;CONFORMANCE" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "ho2_add_plugin(${name}): SOURCES is required")
  endif()
  add_library(${name} MODULE ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES
    OUTPUT_NAME ho2_${name}
    PREFIX lib
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(TARGET ho2_framework)
    target_link_libraries(${name} PRIVATE ho2_framework ${ARG_LIBS})
  else()
    target_link_libraries(${name} PRIVATE ho2::framework ${ARG_LIBS})
  endif()
  target_compile_features(${name} PRIVATE cxx_std_20)

  if(DEFINED HO2_PLUGIN_OUTPUT_DIR)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${HO2_PLUGIN_OUTPUT_DIR})
    # Installed into <prefix>/lib/ho2/plugins, two folders below libho2.so.
    set_target_properties(${name} PROPERTIES INSTALL_RPATH "$ORIGIN/../..")
    install(TARGETS ${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/ho2/plugins COMPONENT plugins)
  elseif(DEFINED HO2_INSTALL_PLUGIN_DIR)
    # Out of tree: `cmake --install` puts the plugin into the ho2 installation's
    # plugin folder.
    set_target_properties(${name} PROPERTIES INSTALL_RPATH "$ORIGIN/../..")
    install(TARGETS ${name} LIBRARY DESTINATION ${HO2_INSTALL_PLUGIN_DIR})
  endif()

  if(TARGET ho2_cli AND NOT ARG_NO_CONFORMANCE AND HO2_BUILD_TESTS)
    if(NOT ARG_CONFORMANCE)
      set(ARG_CONFORMANCE "default")
    endif()
    foreach(case ${ARG_CONFORMANCE})
      if(case STREQUAL "default")
        set(test_name conformance.${name})
        set(set_args "")
      else()
        string(REPLACE "," ";" pairs "${case}")
        string(REPLACE "=" "_" case_tag "${case}")
        string(REPLACE "," "." case_tag "${case_tag}")
        set(test_name conformance.${name}.${case_tag})
        set(set_args "")
        foreach(pair ${pairs})
          list(APPEND set_args --set ${pair})
        endforeach()
      endif()
      add_test(NAME ${test_name} COMMAND ho2_cli conformance $<TARGET_FILE:${name}> ${set_args})
      set_tests_properties(${test_name} PROPERTIES LABELS conformance)
    endforeach()
  endif()
endfunction()
