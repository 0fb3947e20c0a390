#pragma once
// The forward of the fused layer norm (ops_layer_norm.cpp) over a block of rows, by
// the chosen kernel set in single precision (gemm_kernels.hpp: the AVX-512 and AVX2
// sets, layer_norm_vector.hpp), so that a portable build runs the vector code its CPU
// has; the op falls back to Eigen's row expressions where the set has none.
#include "ho2/ad/eigen_core.hpp"

namespace ho2::detail {

// Rows 0 .. rows - 1 of x (cols wide, contiguous): stats[2 i] = rstd =
// 1 / sqrt(var + eps), stats[2 i + 1] = mean; y = f((x - mean) rstd gain + bias) with
// f = tanh when then_tanh, else the identity; xhat (optional) receives (x - mean) rstd.
struct LayerNormBlock {
  const float* x;
  Eigen::Index rows, cols;
  const float* gain;
  const float* bias;
  float eps;
  bool then_tanh;
  float* stats;
  float* xhat;  // null: not kept
  float* y;
};

// The block through the chosen kernel set; false (nothing written) when it has no
// layer norm (Eigen's set).
bool layer_norm_rows(const LayerNormBlock& block);

}  // namespace ho2::detail
