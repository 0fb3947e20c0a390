#include "ho2/threads.hpp"

#include <Eigen/Core>
#include <omp.h>

#include <stdexcept>

namespace ho2 {

void set_num_threads(int n) {
  if (n < 1) throw std::invalid_argument("set_num_threads: n must be >= 1");
  Eigen::setNbThreads(n);
  omp_set_num_threads(n);
}

int num_threads() { return Eigen::nbThreads(); }

}  // namespace ho2
