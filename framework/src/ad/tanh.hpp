#pragma once
// The tanh op's values over contiguous entries: the chosen kernel set's in single
// precision (gemm_kernels.hpp: tanh_vector.hpp on AVX-512 and AVX2, the same function
// as the fused layer norm + tanh), Eigen's otherwise (gemm_dispatch.cpp).
#include "ho2/ad/eigen_core.hpp"

namespace ho2::detail {

void tanh(const float* x, float* y, Eigen::Index n);
void tanh(const double* x, double* y, Eigen::Index n);

}  // namespace ho2::detail
