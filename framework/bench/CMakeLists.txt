# Benchmark programs (not tests): built into build/bin, run by hand.
# With oneDNN (libdnnl-dev, optional) it also measures oneDNN's convolution at the
# conv torso's shapes (onednn_conv_* keys) beside the project's im2col + GEMM.
add_executable(bench_autodiff bench_autodiff.cpp bench_conv_onednn.cpp)
target_link_libraries(bench_autodiff PRIVATE ho2_framework)

# Simulator throughput: each plugin module through the loader next to the raw
# engine loop. Links the mujoco plugin's object library (defined later, in
# simulators/mujoco) to reach the task's own mjModel for the raw loop.
add_executable(bench_simulators bench_simulators.cpp $<TARGET_OBJECTS:mujoco_objects>)
target_link_libraries(bench_simulators PRIVATE ho2_framework mujoco_objects)
target_compile_definitions(bench_simulators PRIVATE HO2_BENCH_PLUGIN_DIR="${HO2_PLUGIN_OUTPUT_DIR}")
add_dependencies(bench_simulators mujoco)
# The Bullet rows' raw loop builds the bullet plugin's scene from its sources.
include(${PROJECT_SOURCE_DIR}/simulators/bullet/bullet_scene.cmake)
target_link_libraries(bench_simulators PRIVATE ho2_bullet_scene)
add_dependencies(bench_simulators bullet)

# Learner steps/s of MPO, RHPO and HO2 at the HO2 paper's gym sizes (Table 3); compiles the
# policy, forward-inference and mpo sources in (no plugin loading in the loop).
set(bench_learner_sources
  ${PROJECT_SOURCE_DIR}/policies/gaussian/gaussian_policy.cpp
  ${PROJECT_SOURCE_DIR}/policies/mixture/mixture_policy.cpp
  ${PROJECT_SOURCE_DIR}/policies/options/options_policy.cpp
  ${PROJECT_SOURCE_DIR}/plugins/forward/forward_inference.cpp
  ${PROJECT_SOURCE_DIR}/optimizers/mpo/mpo_optimizer.cpp
  ${PROJECT_SOURCE_DIR}/optimizers/mpo/mpo_settings.cpp
  ${PROJECT_SOURCE_DIR}/optimizers/mpo/option_critic.cpp
  ${PROJECT_SOURCE_DIR}/optimizers/mpo/dual_variables.cpp
  ${PROJECT_SOURCE_DIR}/optimizers/mpo/task_replication.cpp)
add_executable(bench_learner bench_learner.cpp ${bench_learner_sources})
target_link_libraries(bench_learner PRIVATE ho2_framework ho2_options)

# Actor throughput with the HO2 policy in the loop next to the raw simulator rate,
# and the quickstart's end-to-end rate; loads the plugins as a run does.
add_executable(bench_actors bench_actors.cpp)
target_link_libraries(bench_actors PRIVATE ho2_framework)
target_compile_definitions(bench_actors PRIVATE HO2_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bench_actors mujoco bullet options forward mpo)

# Single-precision GEMM rates on the learner's shapes: ho2's kernels next to the
# packaged OpenBLAS, BLIS and oneDNN (docs/benchmarks.md). Each library is optional
# and linked into bench_gemm alone; one not found is left out, and bench_gemm names
# its Debian package. OpenBLAS comes first on the link line: BLIS defines the same
# BLAS and CBLAS names (bench_gemm calls BLIS by its own, bli_sgemm).
add_executable(bench_gemm bench_gemm.cpp bench_gemm_openblas.cpp bench_gemm_blis.cpp bench_gemm_onednn.cpp)
target_link_libraries(bench_gemm PRIVATE ho2_framework)
# detail::elu (framework/src/ad/elu.hpp) for the libraries' unfused linear_elu
target_include_directories(bench_gemm PRIVATE ${PROJECT_SOURCE_DIR}/framework/src/ad)
find_package(OpenBLAS CONFIG QUIET)
if(OpenBLAS_FOUND)
  target_include_directories(bench_gemm SYSTEM PRIVATE ${OpenBLAS_INCLUDE_DIRS})
  target_link_libraries(bench_gemm PRIVATE ${OpenBLAS_LIBRARIES})
  target_compile_definitions(bench_gemm PRIVATE HO2_BENCH_HAS_OPENBLAS=1)
else()
  message(STATUS "bench_gemm without OpenBLAS (apt-get install libopenblas-dev)")
endif()
find_path(HO2_BLIS_INCLUDE_DIR blis.h PATH_SUFFIXES x86_64-linux-gnu/blis-openmp blis)
find_library(HO2_BLIS_LIBRARY blis PATH_SUFFIXES blis-openmp)
if(HO2_BLIS_INCLUDE_DIR AND HO2_BLIS_LIBRARY)
  target_include_directories(bench_gemm SYSTEM PRIVATE ${HO2_BLIS_INCLUDE_DIR})
  target_link_libraries(bench_gemm PRIVATE ${HO2_BLIS_LIBRARY})
  target_compile_definitions(bench_gemm PRIVATE HO2_BENCH_HAS_BLIS=1)
else()
  message(STATUS "bench_gemm without BLIS (apt-get install libblis-dev)")
endif()
find_package(dnnl CONFIG QUIET)
if(dnnl_FOUND)
  foreach(bench bench_gemm bench_autodiff)
    target_link_libraries(${bench} PRIVATE DNNL::dnnl)
    target_compile_definitions(${bench} PRIVATE HO2_BENCH_HAS_ONEDNN=1)
  endforeach()
else()
  message(STATUS "bench_gemm and bench_autodiff without oneDNN (apt-get install libdnnl-dev)")
endif()

# The distributed transport under mpirun (docs/distributed.md): segments and MB/s
# from actor ranks, parameter pull latency, the learner's rate while receiving.
if(HO2_MPI)
  add_executable(bench_distributed bench_distributed.cpp ${bench_learner_sources})
  target_link_libraries(bench_distributed PRIVATE ho2_framework ho2_options MPI::MPI_CXX)
endif()
