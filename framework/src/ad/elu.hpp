#pragma once
// The tape's one ELU, elu(v) = v for v > 0 and exp(v) - 1 otherwise (the HO2
// paper's activation, Table 3), shared by the elu op and the product's fused
// epilogue so that both give the same value for every entry. In single precision on AVX-512 the
// exponential is exp_nonpositive below, built for the epilogue: it runs after every
// tile of the learner's 256 x 256 products, where Eigen's general pexp costs 7% of a
// product and a plain Taylor series of exp 6%.
#include "ho2/ad/eigen_core.hpp"

#include <algorithm>
#include <type_traits>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace ho2::detail {

#if defined(__AVX512F__)
// exp(x) for x in [-86, 0]: x = (16 m + j) ln 2 / 16 + r with |r| <= ln 2 / 32, so
// exp(x) = 2^m * 2^(j / 16) * exp(r): 2^(j / 16) from a 16-entry table (one register
// permute), exp(r) - 1 by its Taylor series to r^3 / 6 (truncation below 1e-8
// relative, under float's half ulp), 2^m added to the exponent field (2^m * [1, 2)
// stays normal down to -86). Four FMA-unit operations fewer than a degree-7
// polynomial over |r| <= ln 2 / 2 with a two-part ln 2 and scalef: 5.3 instead of 8.1
// cycles per 16 values. The constant 1.5 * 2^23 added to 16 x / ln 2 leaves
// round(16 x / ln 2) = 16 m + j in the low mantissa bits, where the permute reads j
// (its index's low four bits) and a shift by 19 moves m to the exponent field.
inline __m512 exp_nonpositive(__m512 x) {
  alignas(64) static constexpr float kTwoToSixteenths[16] = {
      0x1p+0f,         0x1.0b5586p+0f, 0x1.172b84p+0f, 0x1.2387a6p+0f, 0x1.306fe0p+0f, 0x1.3dea64p+0f,
      0x1.4bfdaep+0f,  0x1.5ab07ep+0f, 0x1.6a09e6p+0f, 0x1.7a1148p+0f, 0x1.8ace54p+0f, 0x1.9c4918p+0f,
      0x1.ae89fap+0f,  0x1.c199bep+0f, 0x1.d5818ep+0f, 0x1.ea4afap+0f};
  const __m512 shifter = _mm512_set1_ps(0x1.8p+23f);
  const __m512 s = _mm512_fmadd_ps(x, _mm512_set1_ps(0x1.715476p+4f), shifter);  // 16 / ln 2
  const __m512 n = _mm512_sub_ps(s, shifter);                                      // 16 m + j
  // ln 2 / 16 in float is 1.2e-10 off: r is off by |n| times that, which moves
  // exp(x) by at most 1e-9 (largest near x = -1), under 2^-24 of the elu
  const __m512 r = _mm512_fnmadd_ps(n, _mm512_set1_ps(0x1.62e430p-5f), x);
  const __m512 table = _mm512_permutexvar_ps(_mm512_castps_si512(s), _mm512_load_ps(kTwoToSixteenths));
  __m512 q = _mm512_fmadd_ps(_mm512_set1_ps(1.0f / 6.0f), r, _mm512_set1_ps(0.5f));
  q = _mm512_mul_ps(_mm512_fmadd_ps(q, r, _mm512_set1_ps(1.0f)), r);  // exp(r) - 1
  const __m512i scaled = _mm512_castps_si512(_mm512_fmadd_ps(table, q, table));
  const __m512i two_to_m = _mm512_and_si512(_mm512_slli_epi32(_mm512_castps_si512(s), 19),
                                            _mm512_set1_epi32(static_cast<int>(0xFF800000u)));
  return _mm512_castsi512_ps(_mm512_add_epi32(scaled, two_to_m));
}

// v where v > 0 or NaN, exp(v) - 1 elsewhere. The exponential's argument is
// -min(|v|, 86) (exp(-86) - 1 is -1 in float like any smaller argument's): v itself
// for v in [-86, 0], and a value never used for v > 0. AVX-512 DQ does it in one range
// instruction; AVX-512 F alone takes max(min(v, 0), -86), the same value for v <= 0.
inline __m512 elu_ps(__m512 v) {
#if defined(__AVX512DQ__)
  const __m512 argument = _mm512_range_ps(v, _mm512_set1_ps(86.0f), 0b1110);  // min |.|, sign set
#else
  const __m512 argument = _mm512_max_ps(_mm512_min_ps(v, _mm512_setzero_ps()), _mm512_set1_ps(-86.0f));
#endif
  const __mmask16 nonpositive = _mm512_cmp_ps_mask(v, _mm512_setzero_ps(), _CMP_LE_OQ);
  return _mm512_mask_sub_ps(v, nonpositive, exp_nonpositive(argument), _mm512_set1_ps(1.0f));
}
#endif

// Eigen functor for x.unaryExpr(): every element, in packets or alone, goes through
// the same packet code (elu_ps for float where it is built), so results do not
// depend on an element's position.
template <class T>
struct EluFunctor {
  T operator()(const T& v) const {
#if defined(__AVX512F__)
    if constexpr (std::is_same_v<T, float>) return _mm512_cvtss_f32(elu_ps(_mm512_set1_ps(v)));
#endif
    // A lone element goes through the packet code too (std::exp rounds differently).
    using Packet = typename Eigen::internal::packet_traits<T>::type;
    return Eigen::internal::pfirst(packetOp(Eigen::internal::pset1<Packet>(v)));
  }
  template <class Packet>
  Packet packetOp(const Packet& v) const {
    namespace ei = Eigen::internal;
#if defined(__AVX512F__)
    // Float packets by width (16, 8 or 4 lanes; the narrower ones widened to 16).
    if constexpr (std::is_same_v<T, float> && sizeof(Packet) == 64) return elu_ps(v);
    if constexpr (std::is_same_v<T, float> && sizeof(Packet) == 32)
      return _mm512_castps512_ps256(elu_ps(_mm512_castps256_ps512(v)));
    if constexpr (std::is_same_v<T, float> && sizeof(Packet) == 16)
      return _mm512_castps512_ps128(elu_ps(_mm512_castps128_ps512(v)));
#endif
    const Packet zero = ei::pzero(v);
    return ei::pselect(ei::pcmp_le(v, zero), ei::psub(ei::pexp(ei::pmin(v, zero)), ei::pset1<Packet>(T(1))), v);
  }
};

}  // namespace ho2::detail

template <class T>
struct Eigen::internal::functor_traits<ho2::detail::EluFunctor<T>> {
  enum { Cost = 20 * NumTraits<T>::MulCost, PacketAccess = packet_traits<T>::HasExp };
};
