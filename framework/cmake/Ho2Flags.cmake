# Compiler flags shared by every target of the project (and by out-of-tree
# plugins, through the exported package).
set(HO2_WARNING_FLAGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(${HO2_WARNING_FLAGS})
  # GCC 12 reports false -Wmaybe-uninitialized inside Eigen with AVX-512 code
  # generation (GCC PR 105593).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_compile_options($<$<CONFIG:Release>:-O3>)
  if(HO2_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()

# HO2_SANITIZE: a comma-separated list for -fsanitize (address,undefined or thread),
# for the project's own build (./ho2.sh test --sanitize LIST). Every error halts the
# program, so a test fails on the first report.
set(HO2_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined or thread")
if(HO2_SANITIZE AND NOT HO2_PACKAGE_CONSUMER)
  add_compile_options(-fsanitize=${HO2_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${HO2_SANITIZE})
endif()

