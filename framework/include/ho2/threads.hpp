#pragma once
// Thread count of the numeric kernels: the tape's matrix products and the framework's
// OpenMP-parallel elementwise loops follow this setting (Eigen's own threading stays
// off, so that results do not depend on it).

namespace ho2 {

// Sets the number of threads for numeric kernels (n >= 1).
void set_num_threads(int n);
// Current number of threads for numeric kernels.
int num_threads();

}  // namespace ho2
