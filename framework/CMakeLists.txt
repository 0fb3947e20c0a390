# The framework library: interfaces, plugin loader, experiment config, autodiff,
# runtime, analysis. Plugins and programs link to it; it links to no plugin and knows
# no algorithm. Beside it: the option machinery (options/), task logic shared by
# simulators (tasks/) and the conformance suites (conformance/), each its own library.
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/ho2/version.hpp @ONLY)

file(GLOB_RECURSE framework_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# Distributed runs: the MPI transport, or the file that says the build has none.
if(HO2_MPI)
  list(FILTER framework_sources EXCLUDE REGEX "/distributed/without_mpi\\.cpp$")
else()
  list(FILTER framework_sources EXCLUDE REGEX "/distributed/mpi/")
endif()
add_library(ho2_framework SHARED ${framework_sources})
add_library(ho2::framework ALIAS ho2_framework)
# The AVX2 kernel set (src/ad/gemm_kernels.hpp) stays AVX2 in a -march=native build on
# an AVX-512 CPU too: its #pragma GCC target adds to the command line's instruction sets.
if(HO2_NATIVE)
  set_source_files_properties(src/ad/gemm_avx2.cpp PROPERTIES COMPILE_OPTIONS -mno-avx512f)
endif()
set_target_properties(ho2_framework PROPERTIES OUTPUT_NAME ho2 EXPORT_NAME framework
                                               VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(ho2_framework PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ho2_framework PUBLIC cxx_std_20)
# Boost 1.74 ships Boost.DLL header-only; std::filesystem replaces Boost.Filesystem.
# EIGEN_DONT_PARALLELIZE: Eigen's own threading would split products by the thread
# count and so change the order entries are summed in; the framework threads them.
target_compile_definitions(ho2_framework PUBLIC BOOST_DLL_USE_STD_FS EIGEN_DONT_PARALLELIZE)
target_link_libraries(ho2_framework
  PUBLIC Eigen3::Eigen Boost::headers OpenMP::OpenMP_CXX Threads::Threads ${CMAKE_DL_LIBS}
  PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json $<$<BOOL:${HO2_MPI}>:MPI::MPI_CXX>)
# Where discovery looks after [plugins] paths and HO2_PLUGIN_PATH: the build's
# plugin folder when libho2.so runs from the build tree, else <libdir>/ho2/plugins.
target_compile_definitions(ho2_framework PRIVATE
  HO2_BUILD_PLUGIN_DIR="${HO2_PLUGIN_OUTPUT_DIR}"
  HO2_BUILD_LIB_DIR="${CMAKE_LIBRARY_OUTPUT_DIRECTORY}")

include(Ho2Library)
add_subdirectory(options)
add_subdirectory(tasks)
add_subdirectory(conformance)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
if(cli_sources)
  add_executable(ho2_cli ${cli_sources})
  set_target_properties(ho2_cli PROPERTIES OUTPUT_NAME ho2)
  target_link_libraries(ho2_cli PRIVATE ho2_framework ho2_conformance CLI11::CLI11 ${HO2_LODEPNG_LIBRARY})
  target_include_directories(ho2_cli PRIVATE ${HO2_LODEPNG_INCLUDE_DIR})
endif()

if(HO2_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

include(Ho2Install)
