#pragma once
// The product for outputs narrower than one vector (n < 16: a policy's mean and scale
// heads, a critic's scalar output and their weight gradients), where the 12 x 32
// register tile of the packed kernel would be mostly padding and Eigen's kernels ran
// at a tenth of the packed rate. Internal to gemm.cpp; same contract as detail::gemm.
#include "ho2/ad/gemm.hpp"

namespace ho2::detail {

#if defined(__AVX512F__)
// c = op(a) op(b) (+ c, or bias +), epilogue applied, for 1 <= c.cols < 16 and a
// depth of at least 1, in single precision, over `threads` threads. Every entry is
// summed by one thread in a fixed order.
void narrow_gemm(MatrixView<const float> a, Op op_a, MatrixView<const float> b, Op op_b, MatrixView<float> c,
                 bool accumulate, const float* bias, Eigen::Index bias_stride, Epilogue epilogue, int threads);
#endif

}  // namespace ho2::detail
