#pragma once
// Row-block parallelism for the tape's memory-bound kernels. Eigen threads its matrix
// products itself; elementwise passes over large batches would otherwise stay on one
// core and dominate a multi-threaded step.
#include <Eigen/Core>
#include <omp.h>

#include <algorithm>

namespace ho2::detail {

// Below this many entries a fork/join costs more than the loop.
inline constexpr Eigen::Index kParallelMinEntries = Eigen::Index(1) << 15;

// Calls f(begin_row, row_count) on disjoint row blocks covering [0, rows), split over
// the kernel threads (ho2::num_threads()) when rows * cols is large. f must not throw.
template <class F>
void parallel_rows(Eigen::Index rows, Eigen::Index cols, F&& f) {
  const int threads = Eigen::nbThreads();
  if (threads <= 1 || rows < 2 || rows * cols < kParallelMinEntries) {
    f(Eigen::Index(0), rows);
    return;
  }
#pragma omp parallel num_threads(threads)
  {
    const Eigen::Index n = omp_get_num_threads();
    const Eigen::Index chunk = (rows + n - 1) / n;
    const Eigen::Index begin = omp_get_thread_num() * chunk;
    const Eigen::Index count = std::min(chunk, rows - begin);
    if (count > 0) f(begin, count);
  }
}

}  // namespace ho2::detail
