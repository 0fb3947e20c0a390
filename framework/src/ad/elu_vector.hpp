#pragma once
// The single-precision elu of the AVX-512 and AVX2 kernel sets, written once for any
// vector type V (gemm_avx512.cpp, gemm_avx2.cpp), with its own exponential built for
// the products' fused epilogue: it runs after every tile of the learner's 256 x 256
// products, where Eigen's general pexp costs 7% of a product and a plain Taylor series
// of exp 6%. Every operation is rounded the same way on both instruction sets, so the
// two give the same bits. Included like gemm_tile.hpp: inside an instruction set's
// #pragma GCC target region, one copy per file.
#include "gemm_kernels.hpp"

namespace ho2::detail {
namespace {

alignas(64) constexpr float kTwoToSixteenths[16] = {
    0x1p+0f,        0x1.0b5586p+0f, 0x1.172b84p+0f, 0x1.2387a6p+0f, 0x1.306fe0p+0f, 0x1.3dea64p+0f,
    0x1.4bfdaep+0f, 0x1.5ab07ep+0f, 0x1.6a09e6p+0f, 0x1.7a1148p+0f, 0x1.8ace54p+0f, 0x1.9c4918p+0f,
    0x1.ae89fap+0f, 0x1.c199bep+0f, 0x1.d5818ep+0f, 0x1.ea4afap+0f};

// exp(x) for x in [-86, 0]: x = (16 m + j) ln 2 / 16 + r with |r| <= ln 2 / 32, so
// exp(x) = 2^m * 2^(j / 16) * exp(r): 2^(j / 16) from a 16-entry table (register
// permutes), exp(r) - 1 by its Taylor series to r^3 / 6 (truncation below 1e-8
// relative, under float's half ulp), 2^m added to the exponent field (2^m * [1, 2)
// stays normal down to -86). Four FMA-unit operations fewer than a degree-7
// polynomial over |r| <= ln 2 / 2 with a two-part ln 2 and scalef: 5.3 instead of 8.1
// cycles per 16 values on AVX-512. The constant 1.5 * 2^23 added to 16 x / ln 2 leaves
// round(16 x / ln 2) = 16 m + j in the low mantissa bits, where the table lookup
// reads j (its index's low four bits) and a shift by 19 moves m to the exponent field.
template <class V>
[[gnu::always_inline]] inline typename V::Reg exp_nonpositive(typename V::Reg x) {
  using Reg = typename V::Reg;
  const Reg shifter = V::set1(0x1.8p+23f);
  const Reg s = V::fmadd(x, V::set1(0x1.715476p+4f), shifter);  // 16 / ln 2
  const Reg n = V::sub(s, shifter);                              // 16 m + j
  // ln 2 / 16 in float is 1.2e-10 off: r is off by |n| times that, which moves
  // exp(x) by at most 1e-9 (largest near x = -1), under 2^-24 of the elu
  const Reg r = V::fnmadd(n, V::set1(0x1.62e430p-5f), x);
  const Reg table = V::lookup16(kTwoToSixteenths, s);
  Reg q = V::fmadd(V::set1(1.0f / 6.0f), r, V::set1(0.5f));
  q = V::mul(V::fmadd(q, r, V::set1(1.0f)), r);  // exp(r) - 1
  return V::add_to_exponent(V::fmadd(table, q, table), s);
}

// v where v > 0 or NaN, exp(v) - 1 elsewhere. The exponential's argument is
// -min(|v|, 86) (exp(-86) - 1 is -1 in float like any smaller argument's): v itself
// for v in [-86, 0], and a value never used for v > 0.
template <class V>
[[gnu::always_inline]] inline typename V::Reg elu_vector(typename V::Reg v) {
  return V::elu_select(v, exp_nonpositive<V>(V::elu_argument(v)));
}

// y[i] = f(x[i]) for n entries, f a function of one vector (a template argument: a
// lambda's call operator would fall outside the instruction set's target region);
// the last, partial vector masked.
template <class V, typename V::Reg (*f)(typename V::Reg)>
void map_entries(const float* x, float* y, Eigen::Index n) {
  Eigen::Index i = 0;
  for (; i + V::kLanes <= n; i += V::kLanes) V::storeu(y + i, f(V::loadu(x + i)));
  if (i == n) return;
  const typename V::Mask rest = V::first(int(n - i));
  V::store_masked(y + i, f(V::load_masked(x + i, rest)), rest);
}

// y[i] = elu(x[i]) for n entries.
template <class V>
void elu_entries(const float* x, float* y, Eigen::Index n) {
  map_entries<V, &elu_vector<V>>(x, y, n);
}

// One value through the vector code (a scalar exponential would round differently).
template <class V>
[[gnu::always_inline]] inline float elu_scalar(float v) {
  return V::first_lane(elu_vector<V>(V::set1(v)));
}

}  // namespace
}  // namespace ho2::detail
