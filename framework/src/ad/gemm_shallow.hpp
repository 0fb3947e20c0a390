#pragma once
// The product for depths below kShallowDepth with outputs of kNarrowCols columns or
// more (the input gradient of the policy's mean and scale heads and of the critic's
// output: 3 or 1 deep, 256 wide), where the packed kernel's packing and per-tile
// set-up are not paid back by so few multiply-adds. Written once for any vector type
// V and included like gemm_tile.hpp (inside an instruction set's #pragma GCC target
// region, one copy per file).
//
// op(B) is copied once into depth rows of whole vectors (zero past n, a few KiB that
// stay in L1); each kernel call finishes V::kShallowRows rows of c across
// kShallowVectors vectors of columns: per depth step, one broadcast of op(A)(i, k)
// per row and one load of the B row per vector. The depth is a template argument
// (one kernel per depth), so its loop unrolls: at a depth of 3 the loop's own
// counting and branches cost as much as its multiply-adds. An entry is its start (zero, c or
// the bias) plus the products in depth order, by one thread, so the result does not
// depend on the thread count or on how the rows are split.
#include "elu_vector.hpp"
#include "gemm_kernels.hpp"

namespace ho2::detail {
namespace {


inline constexpr int kShallowVectors = 4;

template <class V>
struct ShallowProduct {
  const float* a;  // op(A)(i, k) at a[i * a_row + k * a_depth]
  Eigen::Index a_row, a_depth;
  const float* bp;  // op(B), depth rows of np floats
  Eigen::Index np;
  MatrixView<float> c;
  bool accumulate;
  const float* bias;
  Eigen::Index bias_stride;
  Epilogue epilogue;

  float a_at(Eigen::Index i, Eigen::Index k) const { return a[i * a_row + k * a_depth]; }
  // What entry (i, j .. j + kLanes - 1) starts from; lanes outside `mask` are not read.
  typename V::Reg start(Eigen::Index i, Eigen::Index j, typename V::Mask mask, bool masked) const {
    const float* p = nullptr;
    if (accumulate) p = c.data + i * c.stride + j;
    else if (bias != nullptr) p = bias + i * bias_stride + j;
    if (p == nullptr) return V::zero();
    return masked ? V::load_masked(p, mask) : V::loadu(p);
  }
};

// Rows i .. i + R - 1, columns j .. j + Q kLanes - 1 of c, D deep; only the last
// vector may be partial (masked by `last`).
template <class V, int D, int R, int Q, bool masked>
void shallow_tile(const ShallowProduct<V>& p, Eigen::Index i, Eigen::Index j, typename V::Mask last) {
  using Reg = typename V::Reg;
  constexpr int kLanes = V::kLanes;
  const typename V::Mask full = V::first(kLanes);
  Reg acc[R][Q];
#pragma GCC unroll 4
  for (int r = 0; r < R; ++r)
#pragma GCC unroll 4
    for (int q = 0; q < Q; ++q)
      acc[r][q] = p.start(i + r, j + q * kLanes, q == Q - 1 ? last : full, masked && q == Q - 1);
#pragma GCC unroll 16
  for (int k = 0; k < D; ++k) {
    const float* row = p.bp + k * p.np + j;
    Reg av[R];
#pragma GCC unroll 4
    for (int r = 0; r < R; ++r) av[r] = V::set1(p.a_at(i + r, k));
#pragma GCC unroll 4
    for (int q = 0; q < Q; ++q) {
      const Reg bv = V::load(row + q * kLanes);
#pragma GCC unroll 4
      for (int r = 0; r < R; ++r) acc[r][q] = V::fmadd(av[r], bv, acc[r][q]);
    }
  }
#pragma GCC unroll 4
  for (int r = 0; r < R; ++r) {
    float* out = p.c.data + (i + r) * p.c.stride + j;
#pragma GCC unroll 4
    for (int q = 0; q < Q; ++q) {
      const Reg v = p.epilogue == Epilogue::kElu ? elu_vector<V>(acc[r][q]) : acc[r][q];
      if (masked && q == Q - 1) V::store_masked(out + q * kLanes, v, last);
      else V::storeu(out + q * kLanes, v);
    }
  }
}

// Rows i .. i + R - 1 of c, every column: blocks of Q vectors, then single vectors,
// the last one masked when n is not a whole number of vectors.
template <class V, int D, int R>
void shallow_rows(const ShallowProduct<V>& p, Eigen::Index i) {
  constexpr int kLanes = V::kLanes;
  const Eigen::Index n = p.c.cols, whole = n / kLanes;
  const typename V::Mask none = V::first(0);
  Eigen::Index v = 0;
  for (; v + kShallowVectors <= whole; v += kShallowVectors)
    shallow_tile<V, D, R, kShallowVectors, false>(p, i, v * kLanes, none);
  for (; v < whole; ++v) shallow_tile<V, D, R, 1, false>(p, i, v * kLanes, none);
  if (whole * kLanes < n) shallow_tile<V, D, R, 1, true>(p, i, whole * kLanes, V::first(int(n - whole * kLanes)));
}

// op(B) as depth rows of np floats (zero past n), cache-line aligned, kept by the
// calling thread.
const float* shallow_panel(MatrixView<const float> b, Op op_b, Eigen::Index depth, Eigen::Index n, Eigen::Index np) {
  float* panel = thread_scratch(std::size_t(depth) * std::size_t(np));
  for (Eigen::Index k = 0; k < depth; ++k) {
    float* row = panel + k * np;
    for (Eigen::Index j = 0; j < n; ++j) row[j] = op_b == Op::kNone ? b.data[k * b.stride + j] : b.data[j * b.stride + k];
    std::fill(row + n, row + np, 0.0f);
  }
  return panel;
}

template <class V, int D>
void shallow_product(const ShallowProduct<V>& p, int threads) {
  constexpr int R = V::kShallowRows;
  const Eigen::Index groups = p.c.rows / R;
  if (threads <= 1 || groups < 2) {
    for (Eigen::Index g = 0; g < groups; ++g) shallow_rows<V, D, R>(p, g * R);
  } else {
#pragma omp parallel for num_threads(threads) schedule(static)
    for (Eigen::Index g = 0; g < groups; ++g) shallow_rows<V, D, R>(p, g * R);
  }
  for (Eigen::Index i = groups * R; i < p.c.rows; ++i) shallow_rows<V, D, 1>(p, i);
}

template <class V, std::size_t... I>
constexpr auto shallow_products(std::index_sequence<I...>) {
  return std::array<void (*)(const ShallowProduct<V>&, int), sizeof...(I)>{&shallow_product<V, int(I) + 1>...};
}

// The shallow product of FloatKernels::shallow: depth in [1, kShallowDepth), any n.
template <class V>
void shallow_gemm(MatrixView<const float> a, Op op_a, MatrixView<const float> b, Op op_b, MatrixView<float> c,
                  bool accumulate, const float* bias, Eigen::Index bias_stride, Epilogue epilogue, int threads) {
  static constexpr auto kProducts = shallow_products<V>(std::make_index_sequence<kShallowDepth - 1>());
  const bool ta = op_a == Op::kTranspose;
  const Eigen::Index depth = ta ? a.rows : a.cols;
  const Eigen::Index np = (c.cols + V::kLanes - 1) / V::kLanes * V::kLanes;
  const float* panel = shallow_panel(b, op_b, depth, c.cols, np);
  const ShallowProduct<V> p{a.data, ta ? 1 : a.stride, ta ? a.stride : 1, panel, np, c, accumulate, bias,
                            bias_stride, epilogue};
  kProducts[std::size_t(depth - 1)](p, threads);
}

}  // namespace
}  // namespace ho2::detail
