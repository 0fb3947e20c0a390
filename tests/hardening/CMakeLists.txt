# Hostile and corrupt input: a deterministic mutation test of every reader of
# untrusted bytes (ctest label `hardening`), and libFuzzer targets of the same
# readers with HO2_FUZZ=ON and Clang (README.md in this folder).
add_library(ho2_hardening_harness STATIC harness.cpp)
target_link_libraries(ho2_hardening_harness PUBLIC ho2_framework)
# The plugins the starting inputs need: the checkpoint experiment (the point mass with HO2)
# and enough libraries for the manifest corpus; the config loader finds all built.
set(hardening_plugins pointmass options forward mpo gaussian mixture)

ho2_add_test(NAME test_hardening SOURCES test_hardening.cpp LIBS ho2_hardening_harness LABELS hardening TIMEOUT 900)
add_dependencies(test_hardening ${hardening_plugins})

option(HO2_FUZZ "Build the libFuzzer targets fuzz_config, fuzz_checkpoint, fuzz_manifest (Clang only)" OFF)
if(HO2_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(WARNING "HO2_FUZZ=ON needs Clang's libFuzzer, this build uses ${CMAKE_CXX_COMPILER_ID}: "
                  "no fuzz targets. Configure a separate build folder with CXX=clang++ (tests/hardening/README.md).")
elseif(HO2_FUZZ)
  # Coverage for the fuzzer's guidance where the readers live.
  foreach(instrumented ho2_framework mpo ho2_hardening_harness)
    target_compile_options(${instrumented} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
  foreach(reader config checkpoint manifest)
    add_executable(fuzz_${reader} fuzz_${reader}.cpp)
    set_target_properties(fuzz_${reader} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    target_link_libraries(fuzz_${reader} PRIVATE ho2_hardening_harness)
    target_compile_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(fuzz_${reader} PRIVATE HO2_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(fuzz_${reader} ${hardening_plugins})
  endforeach()
endif()
