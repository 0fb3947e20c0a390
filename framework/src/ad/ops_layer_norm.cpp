// Fused per-row layer norm, alone or followed by tanh (the torsos' first layer,
// HO2 paper, Table 3). One node instead of five (six) keeps the (R x C) passes over a
// large batch to one forward and two backward.
#include "ho2/ad/ops.hpp"
#include "ho2/ad/parallel.hpp"

#include "layer_norm_rows.hpp"

#include <cmath>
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

// The forward's rows in Eigen's expressions (double precision, and single precision
// where the chosen kernel set has no layer norm; layer_norm_rows.hpp has the vector
// code). Row i: aux2(i) = [rstd, mean] with rstd = 1 / sqrt(var + eps); then
// y = f((x - mean) * (rstd * gain) + bias), or with xhat kept (a backward follows),
// xhat = (x - mean) * rstd and y = f(xhat * gain + bias), f = tanh or the identity.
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
  // Rows s .. s + c - 1, statistics for the whole block first: consecutive rows'
  // reduction chains then overlap instead of each waiting on the row before.
  void block(Index s, Index c, T* stats, T* xhat, T* y) const {
    const Index cols = x.cols();
    for (Index i = s; i < s + c; ++i) statistics(i, stats + 2 * i);
    for (Index i = s; i < s + c; ++i)
      output(i, stats + 2 * i, xhat != nullptr ? xhat + i * cols : nullptr, y + i * cols);
  }
};

// The single-precision block through the chosen kernel set where it has a layer norm.
bool vector_block(const LayerNormRows<float>& rows, Index s, Index c, float* stats, float* xhat, float* y) {
  const Index cols = rows.x.cols();
  return detail::layer_norm_rows({rows.x.data() + s * cols, c, cols, rows.gain.data(), rows.bias.data(), rows.eps,
                                  rows.then_tanh, stats + 2 * s, xhat != nullptr ? xhat + s * cols : nullptr,
                                  y + s * cols});
}
bool vector_block(const LayerNormRows<double>&, Index, Index, double*, double*, double*) { return false; }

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
  T* xhat = keep_xhat ? n.aux.data() : nullptr;
  parallel_rows(xv.rows(), xv.cols(), [&](Index s, Index c) {
    if (!vector_block(rows, s, c, n.aux2.data(), xhat, n.value.data()))
      rows.block(s, c, n.aux2.data(), xhat, n.value.data());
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
