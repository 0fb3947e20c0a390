#pragma once
// The packed product's register-tile micro-kernel, written once for any vector type V
// (the instruction set's operations, defined by gemm_avx512.cpp and gemm_avx2.cpp).
// Included by those files only, inside their #pragma GCC target region and after
// every system header, so that these functions are compiled for that instruction set;
// the unnamed namespace gives each file its own copy (no function here may be shared
// between two instruction sets by the linker).
#include "elu_vector.hpp"
#include "gemm_kernels.hpp"

namespace ho2::detail {
namespace {

template <class V, Epilogue epilogue>
[[gnu::always_inline]] inline typename V::Reg finish(typename V::Reg v) {
  if constexpr (epilogue == Epilogue::kElu) return elu_vector<V>(v);
  return v;
}

// Row r of a finished tile: v0, v1 (columns col .. col + 2 kLanes - 1, lanes past m0 /
// m1 off) stored at p, or with a RowDot added to the row's partial sum instead,
// columns col + l then col + kLanes + l (the narrow product's order).
template <class V, bool masked>
[[gnu::always_inline]] inline void emit_row(float* p, typename V::Reg v0, typename V::Reg v1, typename V::Mask m0,
                                            typename V::Mask m1, StripDot* dot, int r, Eigen::Index col) {
  if (dot != nullptr) {
    const float* w = dot->weights[r] + col;
    const typename V::Reg w0 = masked ? V::load_masked(w, m0) : V::loadu(w);
    const typename V::Reg w1 = masked ? V::load_masked(w + V::kLanes, m1) : V::loadu(w + V::kLanes);
    V::store(dot->partial[r], V::fmadd(v1, w1, V::fmadd(v0, w0, V::load(dot->partial[r]))));
    return;
  }
  if constexpr (masked) {
    V::store_masked(p, v0, m0);
    V::store_masked(p + V::kLanes, v1, m1);
  } else {
    V::storeu(p, v0);
    V::storeu(p + V::kLanes, v1);
  }
}

// Stores the finished accumulators of TileCall t (start and epilogue applied): rows
// 0 .. mr - 1 (all_rows) or 0 .. t.rows - 1; masked: only the columns in m0, m1.
template <class V, Start start, Epilogue epilogue, bool masked, bool all_rows, int mr>
[[gnu::always_inline]] inline void store_tile(const TileCall& t, const typename V::Reg (&acc)[mr][2],
                                              typename V::Mask m0, typename V::Mask m1) {
  constexpr int kLanes = V::kLanes;
  auto load = [&](const float* p, typename V::Mask m) { return masked ? V::load_masked(p, m) : V::loadu(p); };
  typename V::Reg base0 = V::zero(), base1 = V::zero();
  if constexpr (start == Start::kBias) {
    base0 = V::load_masked(t.bias, m0);
    base1 = V::load_masked(t.bias + kLanes, m1);
  }
#pragma GCC unroll 12
  for (int r = 0; r < mr; ++r) {
    if (!all_rows && r >= t.rows) break;
    float* p = t.c + r * t.ldc;
    if constexpr (start == Start::kAdd) {
      base0 = load(p, m0);
      base1 = load(p + kLanes, m1);
    } else if constexpr (start == Start::kBias) {
      if (t.bias_stride != 0) {
        base0 = load(t.bias + r * t.bias_stride, m0);
        base1 = load(t.bias + r * t.bias_stride + kLanes, m1);
      }
    }
    emit_row<V, masked>(p, finish<V, epilogue>(V::add(base0, acc[r][0])),
                        finish<V, epilogue>(V::add(base1, acc[r][1])), m0, m1, t.dot, r, t.col);
  }
}

// The tile of TileCall t with mr rows of two vectors, its start, epilogue and strip
// layout (direct_a: A's own rows) fixed at compile time.
template <class V, Start start, Epilogue epilogue, bool direct_a, int mr>
[[gnu::always_inline]] inline void micro_kernel(const TileCall& t) {
  using Reg = typename V::Reg;
  constexpr int kLanes = V::kLanes;
  const float* __restrict ap = t.ap;
  const float* __restrict bp = t.bp;
  const Eigen::Index lda = t.lda, ldb = t.ldb;
  const int kc = t.kc;
  Reg acc[mr][2];
#pragma GCC unroll 12
  for (int r = 0; r < mr; ++r) acc[r][0] = acc[r][1] = V::zero();
#pragma GCC unroll 4
  for (int k = 0; k < kc; ++k) {
    const Reg b0 = V::loadu(bp + k * ldb);
    const Reg b1 = V::loadu(bp + k * ldb + kLanes);
#pragma GCC unroll 12
    for (int r = 0; r < mr; ++r) {
      const Reg a = V::set1(direct_a ? ap[r * lda + k] : ap[k * mr + r]);
      acc[r][0] = V::fmadd(a, b0, acc[r][0]);
      acc[r][1] = V::fmadd(a, b1, acc[r][1]);
    }
  }
  const typename V::Mask m0 = V::first(std::min(t.cols, kLanes));
  const typename V::Mask m1 = V::first(std::clamp(t.cols - kLanes, 0, kLanes));
  // Whole rows are stored without masks: masked stores cost 2-3% of a product even
  // with every lane set.
  if (t.cols < 2 * kLanes) return store_tile<V, start, epilogue, true, false>(t, acc, m0, m1);
  if (t.rows < mr) return store_tile<V, start, epilogue, false, false>(t, acc, m0, m1);
  store_tile<V, start, epilogue, false, true>(t, acc, m0, m1);
}

// One micro-kernel call with the start, the epilogue, the strip's layout and its
// height (mr or mr_tail) as compile-time choices.
template <class V, int mr, int mr_tail>
void run_tile(const TileCall& t) {
  auto with_start = [&]<Epilogue e, bool direct, int height>() {
    switch (t.start) {
      case Start::kStore: return micro_kernel<V, Start::kStore, e, direct, height>(t);
      case Start::kAdd: return micro_kernel<V, Start::kAdd, e, direct, height>(t);
      case Start::kBias: return micro_kernel<V, Start::kBias, e, direct, height>(t);
    }
  };
  auto with_epilogue = [&]<bool direct, int height>() {
    if (t.epilogue == Epilogue::kElu) return with_start.template operator()<Epilogue::kElu, direct, height>();
    return with_start.template operator()<Epilogue::kNone, direct, height>();
  };
  auto with_layout = [&]<int height>() {
    if (t.lda != 0) return with_epilogue.template operator()<true, height>();
    return with_epilogue.template operator()<false, height>();
  };
  if (t.height == mr_tail) return with_layout.template operator()<mr_tail>();
  with_layout.template operator()<mr>();
}

}  // namespace
}  // namespace ho2::detail
