#pragma once
// The tape's one ELU, elu(v) = max(v, 0) + exp(min(v, 0)) - 1 (seed Table 3's
// activation), shared by the elu op and the product's fused epilogue so that both
// give the same value for every entry. In single precision on AVX-512 the
// exponential is exp_nonpositive below: the argument is never positive, so no
// overflow handling is needed, and 2^n is applied by one scalef; it costs about half
// of Eigen's general pexp, which was 7% of the learner's 256 x 256 products.
#include "ho2/ad/eigen_core.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace ho2::detail {

#if defined(__AVX512F__)
// exp(x) for x <= 0 (and NaN): x = n ln 2 + r with n = round(x / ln 2), |r| <= ln 2 / 2,
// ln 2 split in a high part exact in float and a low correction (Cody-Waite), then
// exp(r) by its Taylor series to r^7 / 7! (truncation below 6e-9 relative, under
// float's half ulp) and 2^n by scalef, which rounds to zero below float's range.
// Arguments under -104 are clamped there (exp is 0 in float either way; -inf would
// otherwise give inf - inf); _mm512_max_ps returns its second operand for NaN, so
// NaN goes through.
inline __m512 exp_nonpositive(__m512 x) {
  x = _mm512_max_ps(_mm512_set1_ps(-104.0f), x);
  const __m512 n = _mm512_roundscale_ps(_mm512_mul_ps(x, _mm512_set1_ps(1.44269504088896341f)),
                                        _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m512 r = _mm512_fnmadd_ps(n, _mm512_set1_ps(0.693145751953125f), x);  // ln 2 high: 12 significant bits
  r = _mm512_fnmadd_ps(n, _mm512_set1_ps(1.428606765330187e-06f), r);     // ln 2 - high
  __m512 p = _mm512_set1_ps(1.0f / 5040.0f);
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f / 720.0f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f / 120.0f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f / 24.0f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f / 6.0f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(0.5f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f));
  return _mm512_scalef_ps(p, n);
}

// (max(v, 0) + exp(min(v, 0))) - 1, NaN in giving NaN out (operand order of max/min).
inline __m512 elu_ps(__m512 v) {
  const __m512 zero = _mm512_setzero_ps();
  return _mm512_sub_ps(_mm512_add_ps(_mm512_max_ps(zero, v), exp_nonpositive(_mm512_min_ps(zero, v))),
                       _mm512_set1_ps(1.0f));
}
#endif

// Eigen functor for x.unaryExpr(): every float element, in packets or alone, goes
// through elu_ps where it is built, so results do not depend on an element's position.
template <class T>
struct EluFunctor {
  T operator()(const T& v) const {
#if defined(__AVX512F__)
    if constexpr (std::is_same_v<T, float>) return _mm512_cvtss_f32(elu_ps(_mm512_set1_ps(v)));
#endif
    return (std::max(v, T(0)) + std::exp(std::min(v, T(0)))) - T(1);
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
    return ei::psub(ei::padd(ei::pmax(v, zero), ei::pexp(ei::pmin(v, zero))), ei::pset1<Packet>(T(1)));
  }
};

}  // namespace ho2::detail

template <class T>
struct Eigen::internal::functor_traits<ho2::detail::EluFunctor<T>> {
  enum { Cost = 20 * NumTraits<T>::MulCost, PacketAccess = packet_traits<T>::HasExp };
};
