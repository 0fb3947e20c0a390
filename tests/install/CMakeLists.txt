# `cmake --install` of this build tree into a temporary prefix, then plugins/template
# built out of tree against the installed package and loaded by the installed ho2.
# Needs the framework and the ho2 program built (ctest after a full build).
if(TARGET ho2_cli)
  add_test(NAME install.template_out_of_tree
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_and_build_template.sh
            ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/plugins/template ${CMAKE_CXX_COMPILER})
  set_tests_properties(install.template_out_of_tree PROPERTIES LABELS install TIMEOUT 600)
endif()
