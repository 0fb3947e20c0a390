cmake_minimum_required(VERSION 3.25)
project(ho2 VERSION 0.1.0 DESCRIPTION "Hierarchical off-policy option learning (HO2, RHPO, MPO)" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(HO2_NATIVE "Generate code for this machine's CPU (-march=native)" ON)
option(HO2_BUILD_TESTS "Build the test suite" ON)
set(HO2_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined or thread (empty: none)")
# A sanitizer build measures nothing worth reporting: it skips the bench_* programs.
if(HO2_SANITIZE)
  option(HO2_BUILD_BENCHMARKS "Build the bench_* programs" OFF)
else()
  option(HO2_BUILD_BENCHMARKS "Build the bench_* programs" ON)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Layout of the build tree that the runtime and the tests rely on.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(HO2_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/plugins)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/framework/cmake)
include(Ho2Dependencies)
include(Ho2Flags)
include(Ho2Plugin)
include(Ho2Testing)

# Before any folder adds tests: plugin folders register theirs too.
if(HO2_BUILD_TESTS)
  enable_testing()
  ho2_tests_use_build_tmpdir()
endif()

add_subdirectory(framework)

# Every plugin folder is picked up: adding one needs no edit here.
foreach(kind_dir plugins simulators policies optimizers)
  file(GLOB plugin_lists CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${kind_dir}/*/CMakeLists.txt)
  list(SORT plugin_lists)
  foreach(list_file ${plugin_lists})
    get_filename_component(plugin_dir ${list_file} DIRECTORY)
    add_subdirectory(${plugin_dir})
  endforeach()
endforeach()

if(EXISTS ${PROJECT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()

if(HO2_BUILD_TESTS)
  add_subdirectory(tests)
endif()
