# Benchmark programs (not tests): built into build/bin, run by hand.
add_executable(bench_autodiff bench_autodiff.cpp)
target_link_libraries(bench_autodiff PRIVATE ho2_framework)
