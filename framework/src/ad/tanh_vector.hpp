#pragma once
// The single-precision tanh of the AVX-512 and AVX2 kernel sets (the torsos' layer
// norm + tanh, HO2 paper, Table 3, and the tanh op), written once for any vector type
// V and included like elu_vector.hpp: inside an instruction set's #pragma GCC target
// region, one copy per file. Every operation rounds the same way on both sets, so
// the two give the same bits. Eigen's packet tanh would be as fast, but it exists
// only for the instruction sets a file is compiled for, not under a target pragma, so
// a portable build could not run it on a wider CPU.
#include "elu_vector.hpp"

namespace ho2::detail {
namespace {

// tanh(v) = v P(v^2) / Q(v^2) for |v| <= 9, P and Q of degree 4 with P(0) = Q(0) = 1
// (so tiny v come back unchanged), fitted by this project to the relative error of
// tanh over [1e-4, 9] (iteratively reweighted least squares): 0.35 x 2^-24 in exact
// arithmetic, 4.5 x 2^-24 evaluated in float (tested; Eigen's tanh 4.3). Past 9 tanh rounds to +-1,
// which the clamped quotient gives. NaN stays NaN (the clamp keeps a NaN second
// operand), +-inf gives +-1.
template <class V>
[[gnu::always_inline]] inline typename V::Reg tanh_vector(typename V::Reg v) {
  using Reg = typename V::Reg;
  const Reg x = V::max(V::set1(-9.0f), V::min(V::set1(9.0f), v));
  const Reg y = V::mul(x, x);
  Reg p = V::fmadd(V::set1(0x1.cad8cap-27f), y, V::set1(0x1.59c1e0p-16f));
  p = V::fmadd(p, y, V::set1(0x1.ca2bc6p-9f));
  p = V::fmadd(p, y, V::set1(0x1.120b04p-3f));
  p = V::fmadd(p, y, V::set1(1.0f));
  Reg q = V::fmadd(V::set1(0x1.a17d96p-21f), y, V::set1(0x1.58852cp-12f));
  q = V::fmadd(q, y, V::set1(0x1.a7f798p-6f));
  q = V::fmadd(q, y, V::set1(0x1.de5accp-2f));
  q = V::fmadd(q, y, V::set1(1.0f));
  return V::div(V::mul(x, p), q);
}

// y[i] = tanh(x[i]) for n entries (elu_vector.hpp's map_entries).
template <class V>
void tanh_entries(const float* x, float* y, Eigen::Index n) {
  map_entries<V, &tanh_vector<V>>(x, y, n);
}

}  // namespace
}  // namespace ho2::detail
