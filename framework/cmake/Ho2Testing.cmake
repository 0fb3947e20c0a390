# ho2_add_test(NAME <name> SOURCES <files>... [LIBS <targets>...] [LABELS <l>...]
#              [TIMEOUT <seconds>])
#
# A doctest executable linked to the framework and registered with ctest. Test
# executables stay in their folder of the build tree; programs go to build/bin.
include_guard(GLOBAL)

function(ho2_add_test)
  cmake_parse_arguments(ARG "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT HO2_BUILD_TESTS)
    return()
  endif()
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  set_target_properties(${ARG_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  target_link_libraries(${ARG_NAME} PRIVATE ho2_doctest_main ho2_framework ${ARG_LIBS})
  add_test(NAME ${ARG_NAME} COMMAND ${ARG_NAME})
  target_compile_definitions(${ARG_NAME} PRIVATE HO2_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 HO2_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(props "")
  if(ARG_LABELS)
    list(APPEND props LABELS "${ARG_LABELS}")
  endif()
  if(ARG_TIMEOUT)
    list(APPEND props TIMEOUT ${ARG_TIMEOUT})
  endif()
  if(props)
    set_tests_properties(${ARG_NAME} PROPERTIES ${props})
  endif()
endfunction()

# Every test's TMPDIR (which std::filesystem::temp_directory_path and mktemp follow)
# is a folder of this build tree, so two builds' suites (native and portable, or a
# sanitizer build) can run at once without sharing scratch files. ctest reads the
# include file before it starts a test, and tests inherit its environment.
function(ho2_tests_use_build_tmpdir)
  set(tmpdir ${PROJECT_BINARY_DIR}/test-tmp)
  set(script ${PROJECT_BINARY_DIR}/ho2_test_environment.cmake)
  file(WRITE ${script} "file(MAKE_DIRECTORY \"${tmpdir}\")\nset(ENV{TMPDIR} \"${tmpdir}\")\n")
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY TEST_INCLUDE_FILES ${script})
endfunction()
