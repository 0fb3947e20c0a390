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

# HO2_SANITIZE: "address,undefined" (ASan + UBSan) or "thread" (TSan), empty for
# none. Every error halts the program (-fno-sanitize-recover), so a finding fails
# its test instead of scrolling past; -g1 gives the reports file and line. -O1
# (after the build type's -O3, so it wins) is the sanitizers' recommended level, and
# compiles faster than -O3.
if(HO2_SANITIZE)
  if(NOT HO2_SANITIZE MATCHES "^(address,undefined|undefined,address|address|undefined|thread)$")
    message(FATAL_ERROR "HO2_SANITIZE=${HO2_SANITIZE}: expected address,undefined, address, undefined or thread")
  endif()
  set(HO2_SANITIZE_FLAGS -fsanitize=${HO2_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g1 -O1)
  add_compile_options(${HO2_SANITIZE_FLAGS})
  add_link_options(-fsanitize=${HO2_SANITIZE})
endif()
