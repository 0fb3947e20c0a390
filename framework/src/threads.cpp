#include "ho2/threads.hpp"

#include <omp.h>

#include <atomic>
#include <stdexcept>

namespace ho2 {
namespace {
// One count for every thread of the process (OpenMP's own setting is per thread,
// and the learner runs on a thread of its own).
std::atomic<int> g_threads{omp_get_max_threads()};
}  // namespace

// Eigen is built without its own threading (EIGEN_DONT_PARALLELIZE): how it splits a
// product over threads changes the order an entry is summed in, so the framework
// splits the work itself (detail::gemm, parallel_rows) in a way that does not
// depend on the count.
void set_num_threads(int n) {
  if (n < 1) throw std::invalid_argument("set_num_threads: n must be >= 1");
  omp_set_num_threads(n);
  g_threads = n;
}

int num_threads() { return g_threads; }

}  // namespace ho2
