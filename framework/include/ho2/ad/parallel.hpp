#pragma once
// Row-block parallelism for the tape's kernels: the matrix products (ho2/ad/gemm.hpp)
// and the elementwise passes over large batches, which would otherwise stay on one
// core and dominate a multi-threaded step.
#include <Eigen/Core>
#include <omp.h>

#include <algorithm>
#include <exception>

#include "ho2/threads.hpp"

namespace ho2 {

// Below this many entries a fork/join costs more than the loop.
inline constexpr Eigen::Index kParallelMinEntries = Eigen::Index(1) << 15;

// Calls f(begin_row, row_count) on disjoint row blocks covering [0, rows), split over
// the kernel threads (ho2::num_threads()) when rows * cols is large. f must not throw.
template <class F>
void parallel_rows(Eigen::Index rows, Eigen::Index cols, F&& f) {
  const int threads = ho2::num_threads();
  if (threads <= 1 || rows < 2 || rows * cols < kParallelMinEntries || omp_in_parallel()) {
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

// Calls f(item, worker) for every item in [0, count), the items split over
// `workers` threads (worker in [0, workers): per-worker scratch such as a tape).
// For independent pieces of work that each are a whole network pass: one fork/join
// for all of them instead of one per op, and inside, the products and parallel_rows
// stay single-threaded (they do not nest inside an OpenMP region).
// The first exception thrown by f is rethrown after every item has run.
template <class F>
void parallel_items(int count, int workers, F&& f) {
  std::exception_ptr error;
  if (workers <= 1 || count < 2) {
    for (int i = 0; i < count; ++i) f(i, 0);
    return;
  }
#pragma omp parallel for num_threads(workers) schedule(static)
  for (int i = 0; i < count; ++i) {
    try {
      f(i, omp_get_thread_num());
    } catch (...) {
#pragma omp critical(ho2_parallel_items_error)
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace ho2
