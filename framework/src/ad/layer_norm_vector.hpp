#pragma once
// The fused layer norm's forward rows (layer_norm_rows.hpp) for any vector type V,
// included like gemm_tile.hpp: inside an instruction set's #pragma GCC target region,
// one copy per file. A row is summed in four independent vector chains and stored in
// full vectors unmasked, only its last, partial vector masked (masked stores ran at
// about half speed even with every lane set): a 512 x 256 layer norm + tanh, run 20
// times per E-step, took 46 us with Eigen's row expressions and 34 us with this code
// on AVX-512 (both measured with Eigen's tanh, before tanh_vector.hpp).
#include "layer_norm_rows.hpp"
#include "tanh_vector.hpp"

namespace ho2::detail {
namespace {

template <class V>
struct LayerNormVector {
  using Reg = typename V::Reg;
  using Mask = typename V::Mask;
  const LayerNormBlock& b;

  // Sum over the row of f(vector, mask); masked-off lanes must contribute zero.
  template <class F>
  float row_sum(const float* row, F f) const {
    constexpr int kLanes = V::kLanes;
    const Eigen::Index c = b.cols;
    const Mask all = V::first(kLanes);
    Reg a0 = V::zero(), a1 = a0, a2 = a0, a3 = a0;
    Eigen::Index j = 0;
    for (; j + 4 * kLanes <= c; j += 4 * kLanes) {
      a0 = V::add(a0, f(V::loadu(row + j), all));
      a1 = V::add(a1, f(V::loadu(row + j + kLanes), all));
      a2 = V::add(a2, f(V::loadu(row + j + 2 * kLanes), all));
      a3 = V::add(a3, f(V::loadu(row + j + 3 * kLanes), all));
    }
    for (; j + kLanes <= c; j += kLanes) a0 = V::add(a0, f(V::loadu(row + j), all));
    if (j < c) {
      const Mask tail = V::first(int(c - j));
      a0 = V::add(a0, f(V::load_masked(row + j, tail), tail));
    }
    return V::sum_lanes(V::add(V::add(a0, a1), V::add(a2, a3)));
  }

  // The summands of the mean and of the variance (named types rather than lambdas: a
  // lambda's call operator would fall outside the instruction set's target region).
  struct Value {
    Reg operator()(Reg v, Mask) const { return v; }
  };
  struct SquaredDeviation {
    Reg mean;
    Reg operator()(Reg v, Mask k) const {
      const Reg d = V::keep(V::sub(v, mean), k);
      return V::mul(d, d);
    }
  };

  void statistics(Eigen::Index i) const {
    const float* row = b.x + i * b.cols;
    const float inv_cols = 1.0f / static_cast<float>(b.cols);
    const float mean = row_sum(row, Value{}) * inv_cols;
    const float var = row_sum(row, SquaredDeviation{V::set1(mean)}) * inv_cols;
    b.stats[2 * i] = 1.0f / std::sqrt(var + b.eps);
    b.stats[2 * i + 1] = mean;
  }

  // Columns [j, j + kLanes) of row i's output, masked by `k` when `masked`.
  template <bool masked>
  void output_vector(Eigen::Index i, Eigen::Index j, Mask k, Reg m, Reg rstd) const {
    auto load = [k](const float* p) { return masked ? V::load_masked(p, k) : V::loadu(p); };
    auto store = [k](float* p, Reg v) {
      if constexpr (masked) V::store_masked(p, v, k);
      else V::storeu(p, v);
    };
    const Reg d = V::sub(load(b.x + i * b.cols + j), m);
    const Reg g = load(b.gain + j), bias = load(b.bias + j);
    Reg v;
    if (b.xhat == nullptr) {
      v = V::fmadd(d, V::mul(rstd, g), bias);
    } else {
      const Reg xh = V::mul(d, rstd);
      store(b.xhat + i * b.cols + j, xh);
      v = V::fmadd(xh, g, bias);
    }
    store(b.y + i * b.cols + j, b.then_tanh ? tanh_vector<V>(v) : v);
  }

  void output(Eigen::Index i) const {
    const Eigen::Index c = b.cols, full = c - c % V::kLanes;
    const Reg m = V::set1(b.stats[2 * i + 1]), rstd = V::set1(b.stats[2 * i]);
    for (Eigen::Index j = 0; j < full; j += V::kLanes) output_vector<false>(i, j, V::first(0), m, rstd);
    if (full < c) output_vector<true>(i, full, V::first(int(c - full)), m, rstd);
  }
};

// Statistics for the whole block first: consecutive rows' reduction chains then
// overlap instead of each waiting on the row before.
template <class V>
void layer_norm_block(const LayerNormBlock& block) {
  const LayerNormVector<V> rows{block};
  for (Eigen::Index i = 0; i < block.rows; ++i) rows.statistics(i);
  for (Eigen::Index i = 0; i < block.rows; ++i) rows.output(i);
}

}  // namespace
}  // namespace ho2::detail
