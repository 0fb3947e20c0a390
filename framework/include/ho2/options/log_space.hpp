#pragma once
// Scalar log-space helpers shared by the fused option ops (option_math, the option
// filter). Probabilities of options multiply along a segment and underflow quickly,
// so every recursion works with log-probabilities; -inf stands for probability 0
// (unreachable switch counts, a mixture's "never continue").
#include <algorithm>
#include <cmath>
#include <limits>

namespace ho2::log_space {

template <class T>
constexpr T neg_inf() {
  return -std::numeric_limits<T>::infinity();
}

// log(e^a + e^b) without overflow; -inf when both are -inf.
template <class T>
T log_add_exp(T a, T b) {
  const T hi = std::max(a, b);
  if (hi == neg_inf<T>()) return hi;
  return hi + std::log1p(std::exp(std::min(a, b) - hi));
}

// e^(x - u) where x <= u, defined as 0 for x == -inf (so that -inf - -inf never
// turns into NaN when both a term and its total are impossible).
template <class T>
T exp_ratio(T x, T u) {
  return x == neg_inf<T>() ? T(0) : std::exp(x - u);
}

// log sigmoid(x) = -softplus(-x), stable for large |x|.
template <class T>
T log_sigmoid(T x) {
  return std::min(x, T(0)) - std::log1p(std::exp(-std::abs(x)));
}

// Writes log_softmax(logits[0..k)) to out[0..k).
template <class T>
void log_softmax_row(const T* logits, T* out, int k) {
  T hi = logits[0];
  for (int i = 1; i < k; ++i) hi = std::max(hi, logits[i]);
  T s = 0;
  for (int i = 0; i < k; ++i) s += std::exp(logits[i] - hi);
  const T lse = hi + std::log(s);
  for (int i = 0; i < k; ++i) out[i] = logits[i] - lse;
}

// Gradient of log_softmax: given d/d(out) in g and the outputs (log-probabilities)
// in logp, adds d/d(logits) = g - softmax * sum(g) into grad.
template <class T>
void log_softmax_row_backward(const T* logp, const T* g, T* grad, int k) {
  T gs = 0;
  for (int i = 0; i < k; ++i) gs += g[i];
  for (int i = 0; i < k; ++i) grad[i] += g[i] - std::exp(logp[i]) * gs;
}

}  // namespace ho2::log_space
