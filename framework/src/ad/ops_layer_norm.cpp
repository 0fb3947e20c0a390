// Fused per-row layer norm, alone or followed by tanh (the torsos' first layer,
// HO2 paper, Table 3). One node instead of five (six) keeps the (R x C) passes over a
// large batch to one forward and two backward.
#include "ho2/ad/ops.hpp"
#include "ho2/ad/parallel.hpp"

#include <cmath>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif
#include <stdexcept>

namespace ho2 {
namespace {

using Eigen::Index;

// Node data: aux = xhat, aux2 = [1 / sqrt(var + eps), mean] per row, i0 = 1 when tanh
// follows (value = tanh(xhat * gain + bias)); aux3 = backward scratch holding
// dL/d(xhat * gain + bias) = g * (1 - value^2) for the tanh form.
//
// With dy the gradient at xhat * gain + bias and dxhat = dy * gain (per row):
//   dx = rstd * (dxhat - mean(dxhat) - xhat * mean(dxhat * xhat)).
template <class T>
void layer_norm_backward(BasicTape<T>& tape, int id) {
  TapeNode<T>& n = tape.node(id);
  const int x = n.inputs[0], gain = n.inputs[1], bias = n.inputs[2];
  const MatrixT<T>& xhat = n.aux;
  if (n.i0 != 0) {
    n.aux3.resize(n.grad.rows(), n.grad.cols());
    parallel_rows(n.grad.rows(), n.grad.cols(), [&](Index s, Index c) {
      n.aux3.middleRows(s, c).array() =
          n.grad.middleRows(s, c).array() * (T(1) - n.value.middleRows(s, c).array().square());
    });
  }
  const MatrixT<T>& dy = n.i0 != 0 ? n.aux3 : n.grad;
  if (tape.node(gain).requires_grad) tape.grad_buffer(gain) += (dy.array() * xhat.array()).colwise().sum().matrix();
  if (tape.node(bias).requires_grad) tape.grad_buffer(bias) += dy.colwise().sum();
  if (!tape.node(x).requires_grad) return;
  bool first = false;
  MatrixT<T>& gx = tape.grad_buffer(x, first);
  const auto g_row = tape.value(gain).row(0).array();
  const T inv_cols = T(1) / static_cast<T>(xhat.cols());
  parallel_rows(xhat.rows(), xhat.cols(), [&](Index s, Index c) {
    for (Index i = s; i < s + c; ++i) {
      const auto dxhat = dy.row(i).array() * g_row;
      const T mean_d = dxhat.sum() * inv_cols;
      const T mean_dx = (dxhat * xhat.row(i).array()).sum() * inv_cols;
      const auto dx = n.aux2(i, 0) * (dxhat - mean_d - xhat.row(i).array() * mean_dx);
      if (first)
        gx.row(i).array() = dx;
      else
        gx.row(i).array() += dx;
    }
  });
}

// The forward's row kernels. Row i: aux2(i) = [rstd, mean] with
// rstd = 1 / sqrt(var + eps); then y = f((x - mean) * (rstd * gain) + bias), or with
// xhat kept (a backward follows), xhat = (x - mean) * rstd and y = f(xhat * gain + bias),
// f = tanh or the identity. The generic form is Eigen's; single precision on AVX-512
// below sums a row in four independent vector chains and stores full vectors
// unmasked (a 512 x 256 layer-norm-tanh, run 20 times per E-step, took 46 us with
// Eigen's row expressions and 34 us with these kernels on the benchmark machine).
template <class T>
struct LayerNormRows {
  const MatrixT<T>& x;
  const MatrixT<T>& gain;
  const MatrixT<T>& bias;
  T eps;
  bool then_tanh;

  void statistics(Eigen::Index i, T* stats) const {
    const T inv_cols = T(1) / static_cast<T>(x.cols());
    stats[1] = x.row(i).sum() * inv_cols;
    stats[0] = T(1) / std::sqrt((x.row(i).array() - stats[1]).square().sum() * inv_cols + eps);
  }
  // y row i from its statistics; xhat (when not null) receives the normalised row.
  void output(Eigen::Index i, const T* stats, T* xhat, T* y) const {
    const Eigen::Index c = x.cols();
    Eigen::Map<Eigen::Array<T, 1, Eigen::Dynamic>> out(y, c);
    const auto g = gain.row(0).array();
    const auto b = bias.row(0).array();
    if (xhat == nullptr) {
      const auto affine = (x.row(i).array() - stats[1]) * (stats[0] * g) + b;
      if (then_tanh) out = affine.tanh();
      else out = affine;
      return;
    }
    Eigen::Map<Eigen::Array<T, 1, Eigen::Dynamic>> xh(xhat, c);
    xh = (x.row(i).array() - stats[1]) * stats[0];
    if (then_tanh) out = (xh * g + b).tanh();
    else out = xh * g + b;
  }
};

#if defined(__AVX512F__)
template <>
struct LayerNormRows<float> {
  const MatrixT<float>& x;
  const MatrixT<float>& gain;
  const MatrixT<float>& bias;
  float eps;
  bool then_tanh;

  __mmask16 tail() const { return __mmask16((1u << (x.cols() % 16)) - 1); }

  // Sum of f(row segment) over the row in four independent chains; f gets a vector
  // and the lane mask (masked-off lanes must contribute zero).
  template <class F>
  float row_sum(const float* row, F f) const {
    const Eigen::Index c = x.cols();
    __m512 a0 = _mm512_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
    Eigen::Index j = 0;
    for (; j + 64 <= c; j += 64) {
      a0 = _mm512_add_ps(a0, f(_mm512_loadu_ps(row + j), __mmask16(0xFFFF)));
      a1 = _mm512_add_ps(a1, f(_mm512_loadu_ps(row + j + 16), __mmask16(0xFFFF)));
      a2 = _mm512_add_ps(a2, f(_mm512_loadu_ps(row + j + 32), __mmask16(0xFFFF)));
      a3 = _mm512_add_ps(a3, f(_mm512_loadu_ps(row + j + 48), __mmask16(0xFFFF)));
    }
    for (; j < c; j += 16) {
      const __mmask16 k = j + 16 <= c ? __mmask16(0xFFFF) : tail();
      a0 = _mm512_add_ps(a0, f(_mm512_maskz_loadu_ps(k, row + j), k));
    }
    return _mm512_reduce_add_ps(_mm512_add_ps(_mm512_add_ps(a0, a1), _mm512_add_ps(a2, a3)));
  }

  void statistics(Eigen::Index i, float* stats) const {
    const float* row = x.data() + i * x.cols();
    const float inv_cols = 1.0f / static_cast<float>(x.cols());
    const float mean = row_sum(row, [](__m512 v, __mmask16) { return v; }) * inv_cols;
    const __m512 m = _mm512_set1_ps(mean);
    const float var = row_sum(row, [m](__m512 v, __mmask16 k) {
                        const __m512 d = _mm512_maskz_sub_ps(k, v, m);
                        return _mm512_mul_ps(d, d);
                      }) * inv_cols;
    stats[1] = mean;
    stats[0] = 1.0f / std::sqrt(var + eps);
  }

  // Columns [j, j + 16) of row i's output; masked (k) only for the last, partial vector
  // (masked stores ran at about half speed even with every lane set).
  template <bool masked>
  void output_vector(const float* row, Eigen::Index j, __mmask16 k, __m512 m, __m512 rstd, float* xhat,
                     float* y) const {
    auto load = [k](const float* p) { return masked ? _mm512_maskz_loadu_ps(k, p) : _mm512_loadu_ps(p); };
    auto store = [k](float* p, __m512 v) {
      if constexpr (masked) _mm512_mask_storeu_ps(p, k, v);
      else _mm512_storeu_ps(p, v);
    };
    const __m512 d = _mm512_sub_ps(load(row + j), m);
    const __m512 g = load(gain.data() + j), b = load(bias.data() + j);
    __m512 v;
    if (xhat == nullptr) {
      v = _mm512_fmadd_ps(d, _mm512_mul_ps(rstd, g), b);
    } else {
      const __m512 xh = _mm512_mul_ps(d, rstd);
      store(xhat + j, xh);
      v = _mm512_fmadd_ps(xh, g, b);
    }
    store(y + j, then_tanh ? Eigen::internal::ptanh(v) : v);
  }

  void output(Eigen::Index i, const float* stats, float* xhat, float* y) const {
    const float* row = x.data() + i * x.cols();
    const Eigen::Index c = x.cols(), full = c - c % 16;
    const __m512 m = _mm512_set1_ps(stats[1]), rstd = _mm512_set1_ps(stats[0]);
    for (Eigen::Index j = 0; j < full; j += 16) output_vector<false>(row, j, 0, m, rstd, xhat, y);
    if (full < c) output_vector<true>(row, full, tail(), m, rstd, xhat, y);
  }
};
#endif

template <class T>
BasicVar<T> layer_norm_node(BasicVar<T> x, BasicVar<T> gain, BasicVar<T> bias, T eps, bool then_tanh) {
  BasicTape<T>& tape = *x.tape;
  if (gain.tape != x.tape || bias.tape != x.tape) throw std::invalid_argument("ad: layer_norm: Vars on different tapes");
  const MatrixT<T>& xv = tape.value(x.id);
  const MatrixT<T>& gv = tape.value(gain.id);
  const MatrixT<T>& bv = tape.value(bias.id);
  if (gv.rows() != 1 || gv.cols() != xv.cols() || bv.rows() != 1 || bv.cols() != xv.cols())
    throw std::invalid_argument("ad: layer_norm: gain and bias must be 1 x cols(x)");
  TapeNode<T>& n = tape.push_node(&layer_norm_backward<T>, {x.id, gain.id, bias.id});
  n.i0 = then_tanh ? 1 : 0;
  n.value.resize(xv.rows(), xv.cols());
  // aux2 row i: [rstd (read by the backward), mean]; aux = xhat, kept only when a
  // backward follows (target networks and actors write the output alone).
  n.aux2.resize(xv.rows(), 2);
  const bool keep_xhat = n.requires_grad;
  if (keep_xhat) n.aux.resize(xv.rows(), xv.cols());
  const LayerNormRows<T> rows{xv, gv, bv, eps, then_tanh};
  const Index cols = xv.cols();
  parallel_rows(xv.rows(), cols, [&](Index s, Index c) {
    // Statistics for the whole block first: consecutive rows' reduction chains then
    // overlap instead of each waiting on the row before.
    for (Index i = s; i < s + c; ++i) rows.statistics(i, n.aux2.data() + 2 * i);
    for (Index i = s; i < s + c; ++i)
      rows.output(i, n.aux2.data() + 2 * i, keep_xhat ? n.aux.data() + i * cols : nullptr, n.value.data() + i * cols);
  });
  return tape.last();
}

}  // namespace

template <class T>
BasicVar<T> layer_norm(BasicVar<T> x, BasicVar<T> gain, BasicVar<T> bias, ScalarOf<T> eps) {
  return layer_norm_node<T>(x, gain, bias, eps, false);
}

template <class T>
BasicVar<T> layer_norm_tanh(BasicVar<T> x, BasicVar<T> gain, BasicVar<T> bias, ScalarOf<T> eps) {
  return layer_norm_node<T>(x, gain, bias, eps, true);
}

template BasicVar<float> layer_norm(BasicVar<float>, BasicVar<float>, BasicVar<float>, float);
template BasicVar<double> layer_norm(BasicVar<double>, BasicVar<double>, BasicVar<double>, double);
template BasicVar<float> layer_norm_tanh(BasicVar<float>, BasicVar<float>, BasicVar<float>, float);
template BasicVar<double> layer_norm_tanh(BasicVar<double>, BasicVar<double>, BasicVar<double>, double);

}  // namespace ho2
