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
