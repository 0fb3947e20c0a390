// Products with fewer than 16 output columns (see gemm_narrow.hpp). An entry of c is a
// dot product of length depth, so the vectors run along the depth (untransposed A:
// a group of rows of A against every column of op(B), reduced across lanes at the
// end) or along the rows of c (transposed A: row k of the stored A holds column k of
// op(A), so 16 entries of a column of c advance together by broadcasts of op(B)(k, j)).
// The output count is a template argument, so a group's accumulators stay in registers.
#include "gemm_narrow.hpp"

#include "elu.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#if defined(__AVX512F__)
#include <immintrin.h>

namespace ho2::detail {
namespace {

constexpr int kLanes = 16;
constexpr int kMaxCols = kLanes - 1;

// Rows (untransposed A) or 16-row column blocks (transposed A) per kernel call for n
// outputs: as many as keep group * n accumulators, the group's operand vectors and
// one more in the 32 vector registers.
constexpr int group_size(int n) { return std::max(1, std::min(8, 22 / n)); }

struct Product {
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
    *p = epilogue == Epilogue::kElu ? EluFunctor<float>{}(v) : v;
  }
  // op(B)(k, j).
  float b_at(Eigen::Index k, Eigen::Index j) const {
    return op_b == Op::kNone ? b.data[k * b.stride + j] : b.data[j * b.stride + k];
  }
};

// Sums of rows row .. row + G - 1 of A (untransposed, depth long) with the N rows of
// bt (op(B) transposed, kp apart, zero past depth) into out.
template <int N, int G>
void row_sums(const Product& p, Eigen::Index row, const float* bt, Eigen::Index kp, float (&out)[G][N]) {
  const float* a = p.a.data + row * p.a.stride;
  const Eigen::Index depth = p.a.cols, stride = p.a.stride;
  __m512 acc[G][N];
#pragma GCC unroll 8
  for (int g = 0; g < G; ++g)
#pragma GCC unroll 15
    for (int j = 0; j < N; ++j) acc[g][j] = _mm512_setzero_ps();
  auto step = [&](Eigen::Index k, __mmask16 mask) {
    __m512 av[G];
#pragma GCC unroll 8
    for (int g = 0; g < G; ++g) av[g] = _mm512_maskz_loadu_ps(mask, a + g * stride + k);
#pragma GCC unroll 15
    for (int j = 0; j < N; ++j) {
      const __m512 bv = _mm512_load_ps(bt + j * kp + k);
#pragma GCC unroll 8
      for (int g = 0; g < G; ++g) acc[g][j] = _mm512_fmadd_ps(av[g], bv, acc[g][j]);
    }
  };
  Eigen::Index k = 0;
  for (; k + kLanes <= depth; k += kLanes) step(k, __mmask16(0xFFFF));
  if (k < depth) step(k, __mmask16((1u << (depth - k)) - 1));
  for (int g = 0; g < G; ++g)
    for (int j = 0; j < N; ++j) out[g][j] = _mm512_reduce_add_ps(acc[g][j]);
}

template <int N, int G>
void finish_rows(const Product& p, Eigen::Index row, const float* bt, Eigen::Index kp) {
  float out[G][N];
  row_sums<N, G>(p, row, bt, kp, out);
  for (int g = 0; g < G; ++g)
    for (int j = 0; j < N; ++j) p.finish(row + g, j, out[g][j]);
}

// Rows row .. row + 16 G - 1 of c for a transposed A (stored depth x m): lane l of
// block g is row row + 16 g + l, rows past m masked off.
template <int N, int G>
void finish_columns(const Product& p, Eigen::Index row) {
  const Eigen::Index m = p.c.rows, depth = p.a.rows, stride = p.a.stride;
  __mmask16 mask[G];
  for (int g = 0; g < G; ++g) {
    const Eigen::Index left = m - row - Eigen::Index(g) * kLanes;
    mask[g] = left >= kLanes ? __mmask16(0xFFFF) : left <= 0 ? __mmask16(0) : __mmask16((1u << left) - 1);
  }
  __m512 acc[G][N];
#pragma GCC unroll 8
  for (int g = 0; g < G; ++g)
#pragma GCC unroll 15
    for (int j = 0; j < N; ++j) acc[g][j] = _mm512_setzero_ps();
  for (Eigen::Index k = 0; k < depth; ++k) {
    const float* ak = p.a.data + k * stride + row;
    __m512 av[G];
#pragma GCC unroll 8
    for (int g = 0; g < G; ++g) av[g] = _mm512_maskz_loadu_ps(mask[g], ak + g * kLanes);
#pragma GCC unroll 15
    for (int j = 0; j < N; ++j) {
      const __m512 bj = _mm512_set1_ps(p.b_at(k, j));
#pragma GCC unroll 8
      for (int g = 0; g < G; ++g) acc[g][j] = _mm512_fmadd_ps(av[g], bj, acc[g][j]);
    }
  }
  alignas(64) float lanes[kLanes];
  for (int g = 0; g < G; ++g) {
    for (int j = 0; j < N; ++j) {
      _mm512_store_ps(lanes, acc[g][j]);
      for (int l = 0; l < kLanes; ++l) {
        const Eigen::Index i = row + Eigen::Index(g) * kLanes + l;
        if (i < m) p.finish(i, j, lanes[l]);
      }
    }
  }
}

// op(B) transposed into N rows kp apart (zeros past depth), cache-line aligned, kept
// by the calling thread.
const float* transposed_b(const Product& p, int n, Eigen::Index depth, Eigen::Index kp) {
  thread_local std::vector<float> buffer;
  const std::size_t need = std::size_t(n) * std::size_t(kp) + kLanes;
  if (buffer.size() < need) buffer.resize(need);
  const auto address = reinterpret_cast<std::uintptr_t>(buffer.data());
  float* bt = buffer.data() + ((64 - address % 64) % 64) / sizeof(float);
  for (int j = 0; j < n; ++j) {
    float* row = bt + j * kp;
    for (Eigen::Index k = 0; k < depth; ++k) row[k] = p.b_at(k, j);
    std::fill(row + depth, row + kp, 0.0f);
  }
  return bt;
}

// Calls f(g) for groups [0, count), over the product's threads (each group writes
// rows of its own, so the result does not depend on the split).
template <class F>
void for_groups(const Product& p, Eigen::Index count, F&& f) {
  if (p.threads <= 1 || count < 2) {
    for (Eigen::Index g = 0; g < count; ++g) f(g);
    return;
  }
#pragma omp parallel for num_threads(p.threads) schedule(static)
  for (Eigen::Index g = 0; g < count; ++g) f(g);
}

template <int N>
void run(const Product& p) {
  constexpr int G = group_size(N);
  const Eigen::Index m = p.c.rows;
  if (p.op_a == Op::kTranspose) {
    constexpr Eigen::Index rows_per_group = Eigen::Index(G) * kLanes;
    for_groups(p, (m + rows_per_group - 1) / rows_per_group,
               [&](Eigen::Index g) { finish_columns<N, G>(p, g * rows_per_group); });
    return;
  }
  const Eigen::Index depth = p.a.cols;
  const Eigen::Index kp = (depth + kLanes - 1) / kLanes * kLanes;
  const float* bt = transposed_b(p, N, depth, kp);
  const Eigen::Index full = m / G;
  for_groups(p, full, [&](Eigen::Index g) { finish_rows<N, G>(p, g * G, bt, kp); });
  for (Eigen::Index row = full * G; row < m; ++row) finish_rows<N, 1>(p, row, bt, kp);
}

using Runner = void (*)(const Product&);
template <std::size_t... I>
constexpr std::array<Runner, sizeof...(I)> runners(std::index_sequence<I...>) {
  return {&run<int(I) + 1>...};
}
constexpr auto kRunners = runners(std::make_index_sequence<kMaxCols>());

}  // namespace

void narrow_gemm(MatrixView<const float> a, Op op_a, MatrixView<const float> b, Op op_b, MatrixView<float> c,
                 bool accumulate, const float* bias, Eigen::Index bias_stride, Epilogue epilogue, int threads) {
  kRunners[std::size_t(c.cols - 1)](Product{a, op_a, b, op_b, c, accumulate, bias, bias_stride, epilogue, threads});
}

}  // namespace ho2::detail
#endif
