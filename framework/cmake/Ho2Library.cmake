include_guard(GLOBAL)

# ho2_add_library(<name> OUTPUT <file name> LINKS <public libraries>): a shared library of
# the framework beside libho2 (the option machinery, the shared task logic, the
# conformance suites), built from the folder's src/*.cpp, exported as ho2::<name> and
# installed with the framework so that out-of-tree plugins link it as well.
function(ho2_add_library name)
  cmake_parse_arguments(ARG "" "OUTPUT" "LINKS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  add_library(ho2_${name} SHARED ${sources})
  add_library(ho2::${name} ALIAS ho2_${name})
  set_target_properties(ho2_${name} PROPERTIES OUTPUT_NAME ${ARG_OUTPUT} EXPORT_NAME ${name}
                        VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                        INSTALL_RPATH "$ORIGIN")
  target_link_libraries(ho2_${name} PUBLIC ho2_framework ${ARG_LINKS})
  install(TARGETS ho2_${name} EXPORT ho2Targets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ho2)
endfunction()
