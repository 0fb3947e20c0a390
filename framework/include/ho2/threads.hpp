#pragma once
// Thread count of the numeric kernels: Eigen's matrix products and the framework's
// OpenMP-parallel elementwise loops both follow this setting.

namespace ho2 {

// Sets the number of threads for numeric kernels (n >= 1).
void set_num_threads(int n);
// Current number of threads for numeric kernels.
int num_threads();

}  // namespace ho2
