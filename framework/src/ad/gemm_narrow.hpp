#pragma once
// The product for outputs narrower than kNarrowCols (a policy's mean and scale heads,
// a critic's scalar output and their weight gradients), where the packed kernel's
// register tile would be mostly padding and Eigen's kernels ran at a tenth of the
// packed rate; written once for any vector type V and included like gemm_tile.hpp
// (inside an instruction set's #pragma GCC target region, one copy per file).
//
// An entry of c is a dot product of length depth, so the vectors run along the depth
// (untransposed A: a group of rows of A against every column of op(B), reduced across
// lanes at the end) or along the rows of c (transposed A: row k of the stored A holds
// column k of op(A), so kLanes entries of a column of c advance together by
// broadcasts of op(B)(k, j)). The output count is a template argument, so a group's
// accumulators stay in registers. Every entry is summed by one thread in a fixed order.
#include "elu_vector.hpp"
#include "gemm_kernels.hpp"

namespace ho2::detail {
namespace {

// Rows (untransposed A) or kLanes-row column blocks (transposed A) per kernel call for
// n outputs: as many as keep group * n accumulators, the group's operand vectors and
// one more in V's registers.
template <class V>
constexpr int group_size(int n) {
  return std::max(1, std::min(V::kNarrowMaxGroup, V::kNarrowAccumulators / n));
}

template <class V>
struct NarrowProduct {
  MatrixView<const float> a;
  Op op_a;
  MatrixView<const float> b;
  Op op_b;
  MatrixView<float> c;
  bool accumulate;
  const float* bias;
  Eigen::Index bias_stride;
  Epilogue epilogue;
  int threads;

  // Entry (i, j) from its sum: what it starts from (c, the bias, or nothing) plus the
  // sum, in the packed kernel's order, through the epilogue.
  void finish(Eigen::Index i, Eigen::Index j, float sum) const {
    float* p = c.data + i * c.stride + j;
    float v = sum;
    if (accumulate)
      v = *p + sum;
    else if (bias != nullptr)
      v = bias[i * bias_stride + j] + sum;
    *p = epilogue == Epilogue::kElu ? elu_scalar<V>(v) : v;
  }
  // op(B)(k, j).
  float b_at(Eigen::Index k, Eigen::Index j) const {
    return op_b == Op::kNone ? b.data[k * b.stride + j] : b.data[j * b.stride + k];
  }
};

// Sums of rows row .. row + G - 1 of A (untransposed, depth long) with the N rows of
// bt (op(B) transposed, kp apart, zero past depth) into out.
template <class V, int N, int G>
void row_sums(const NarrowProduct<V>& p, Eigen::Index row, const float* bt, Eigen::Index kp, float (&out)[G][N]) {
  using Reg = typename V::Reg;
  const float* a = p.a.data + row * p.a.stride;
  const Eigen::Index depth = p.a.cols, stride = p.a.stride;
  Reg acc[G][N];
#pragma GCC unroll 8
  for (int g = 0; g < G; ++g)
#pragma GCC unroll 15
    for (int j = 0; j < N; ++j) acc[g][j] = V::zero();
  auto step = [&]<bool masked>(Eigen::Index k, typename V::Mask mask) {
    Reg av[G];
#pragma GCC unroll 8
    for (int g = 0; g < G; ++g) av[g] = masked ? V::load_masked(a + g * stride + k, mask) : V::loadu(a + g * stride + k);
#pragma GCC unroll 15
    for (int j = 0; j < N; ++j) {
      const Reg bv = V::load(bt + j * kp + k);
#pragma GCC unroll 8
      for (int g = 0; g < G; ++g) acc[g][j] = V::fmadd(av[g], bv, acc[g][j]);
    }
  };
  Eigen::Index k = 0;
  for (; k + V::kLanes <= depth; k += V::kLanes) step.template operator()<false>(k, V::first(V::kLanes));
  if (k < depth) step.template operator()<true>(k, V::first(int(depth - k)));
  for (int g = 0; g < G; ++g)
    for (int j = 0; j < N; ++j) out[g][j] = V::sum_lanes(acc[g][j]);
}

template <class V, int N, int G>
void finish_rows(const NarrowProduct<V>& p, Eigen::Index row, const float* bt, Eigen::Index kp) {
  float out[G][N];
  row_sums<V, N, G>(p, row, bt, kp, out);
  for (int g = 0; g < G; ++g)
    for (int j = 0; j < N; ++j) p.finish(row + g, j, out[g][j]);
}

// Column blocks per kernel call for a transposed A and n outputs: group * n
// accumulators, the n broadcasts of op(B)'s row and a loaded vector in V's registers.
template <class V>
constexpr int column_group_size(int n) {
  return std::max(1, std::min(V::kNarrowMaxGroup, (V::kRegisters - n - 2) / n));
}

// Rows row .. row + kLanes G - 1 of c for a transposed A (stored depth x m): lane l
// of block g is row row + kLanes g + l, rows past m masked off (`masked`: the group
// reaches past m). bt holds op(B) transposed, N rows kp apart.
template <class V, int N, int G, bool masked>
void finish_columns(const NarrowProduct<V>& p, Eigen::Index row, const float* bt, Eigen::Index kp) {
  using Reg = typename V::Reg;
  constexpr int kLanes = V::kLanes;
  const Eigen::Index m = p.c.rows, depth = p.a.rows, stride = p.a.stride;
  typename V::Mask mask[G];
  for (int g = 0; g < G; ++g)
    mask[g] = V::first(int(std::clamp<Eigen::Index>(m - row - Eigen::Index(g) * kLanes, 0, kLanes)));
  Reg acc[G][N];
#pragma GCC unroll 8
  for (int g = 0; g < G; ++g)
#pragma GCC unroll 15
    for (int j = 0; j < N; ++j) acc[g][j] = V::zero();
  for (Eigen::Index k = 0; k < depth; ++k) {
    const float* ak = p.a.data + k * stride + row;
    Reg bk[N];
#pragma GCC unroll 15
    for (int j = 0; j < N; ++j) bk[j] = V::set1(bt[j * kp + k]);
#pragma GCC unroll 8
    for (int g = 0; g < G; ++g) {
      const Reg av = masked ? V::load_masked(ak + g * kLanes, mask[g]) : V::loadu(ak + g * kLanes);
#pragma GCC unroll 15
      for (int j = 0; j < N; ++j) acc[g][j] = V::fmadd(av, bk[j], acc[g][j]);
    }
  }
  alignas(64) float lanes[kLanes];
  for (int g = 0; g < G; ++g) {
    for (int j = 0; j < N; ++j) {
      V::store(lanes, acc[g][j]);
      for (int l = 0; l < kLanes; ++l) {
        const Eigen::Index i = row + Eigen::Index(g) * kLanes + l;
        if (i < m) p.finish(i, j, lanes[l]);
      }
    }
  }
}

// op(B) transposed into N rows kp apart (zeros past depth), cache-line aligned, kept
// by the calling thread.
template <class V>
const float* transposed_b(const NarrowProduct<V>& p, int n, Eigen::Index depth, Eigen::Index kp) {
  float* bt = thread_scratch(std::size_t(n) * std::size_t(kp));
  for (int j = 0; j < n; ++j) {
    float* row = bt + j * kp;
    for (Eigen::Index k = 0; k < depth; ++k) row[k] = p.b_at(k, j);
    std::fill(row + depth, row + kp, 0.0f);
  }
  return bt;
}

// Calls f(g) for groups [0, count), over the product's threads (each group writes
// rows of its own, so the result does not depend on the split).
template <class V, class F>
void for_groups(const NarrowProduct<V>& p, Eigen::Index count, F&& f) {
  if (p.threads <= 1 || count < 2) {
    for (Eigen::Index g = 0; g < count; ++g) f(g);
    return;
  }
#pragma omp parallel for num_threads(p.threads) schedule(static)
  for (Eigen::Index g = 0; g < count; ++g) f(g);
}

template <class V, int N>
void narrow_product(const NarrowProduct<V>& p) {
  const Eigen::Index m = p.c.rows;
  const Eigen::Index depth = p.op_a == Op::kTranspose ? p.a.rows : p.a.cols;
  const Eigen::Index kp = (depth + V::kLanes - 1) / V::kLanes * V::kLanes;
  const float* bt = transposed_b(p, N, depth, kp);
  if (p.op_a == Op::kTranspose) {
    constexpr int G = column_group_size<V>(N);
    constexpr Eigen::Index rows_per_group = Eigen::Index(G) * V::kLanes;
    const Eigen::Index full = m / rows_per_group;
    for_groups(p, full, [&](Eigen::Index g) { finish_columns<V, N, G, false>(p, g * rows_per_group, bt, kp); });
    if (full * rows_per_group < m) finish_columns<V, N, G, true>(p, full * rows_per_group, bt, kp);
    return;
  }
  constexpr int G = group_size<V>(N);
  const Eigen::Index full = m / G;
  for_groups(p, full, [&](Eigen::Index g) { finish_rows<V, N, G>(p, g * G, bt, kp); });
  for (Eigen::Index row = full * G; row < m; ++row) finish_rows<V, N, 1>(p, row, bt, kp);
}

template <class V, std::size_t... I>
constexpr auto narrow_products(std::index_sequence<I...>) {
  return std::array<void (*)(const NarrowProduct<V>&), sizeof...(I)>{&narrow_product<V, int(I) + 1>...};
}

// The narrow product of FloatKernels::narrow: c.cols in [1, kNarrowCols).
template <class V>
void narrow_gemm(MatrixView<const float> a, Op op_a, MatrixView<const float> b, Op op_b, MatrixView<float> c,
                 bool accumulate, const float* bias, Eigen::Index bias_stride, Epilogue epilogue, int threads) {
  static constexpr auto kProducts = narrow_products<V>(std::make_index_sequence<kNarrowCols - 1>());
  kProducts[std::size_t(c.cols - 1)](
      NarrowProduct<V>{a, op_a, b, op_b, c, accumulate, bias, bias_stride, epilogue, threads});
}

}  // namespace
}  // namespace ho2::detail
