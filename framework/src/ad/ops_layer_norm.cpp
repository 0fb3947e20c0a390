// Fused per-row layer norm. One node instead of five keeps the (R x C) passes over a
// large batch to one forward and two backward.
#include "ho2/ad/ops.hpp"
#include "ho2/ad/parallel.hpp"

#include <cmath>
#include <stdexcept>

namespace ho2 {
namespace {

using Eigen::Index;

// With xhat = (x - mean) * rstd and dxhat = g * gain (per row):
//   dx = rstd * (dxhat - mean(dxhat) - xhat * mean(dxhat * xhat)).
template <class T>
void layer_norm_backward(BasicTape<T>& tape, int id) {
  const detail::Node<T>& n = tape.node(id);
  const int x = n.inputs[0], gain = n.inputs[1], bias = n.inputs[2];
  const MatrixT<T>& xhat = n.aux;
  if (tape.node(gain).requires_grad) tape.grad_buffer(gain) += (n.grad.array() * xhat.array()).colwise().sum().matrix();
  if (tape.node(bias).requires_grad) tape.grad_buffer(bias) += n.grad.colwise().sum();
  if (!tape.node(x).requires_grad) return;
  MatrixT<T>& gx = tape.grad_buffer(x);
  const auto g_row = tape.value(gain).row(0).array();
  const T inv_cols = T(1) / static_cast<T>(xhat.cols());
  detail::parallel_rows(xhat.rows(), xhat.cols(), [&](Index s, Index c) {
    for (Index i = s; i < s + c; ++i) {
      const auto dxhat = n.grad.row(i).array() * g_row;
      const T mean_d = dxhat.sum() * inv_cols;
      const T mean_dx = (dxhat * xhat.row(i).array()).sum() * inv_cols;
      gx.row(i).array() += n.aux2(i, 0) * (dxhat - mean_d - xhat.row(i).array() * mean_dx);
    }
  });
}

}  // namespace

template <class T>
BasicVar<T> layer_norm(BasicVar<T> x, BasicVar<T> gain, BasicVar<T> bias, ScalarOf<T> eps) {
  BasicTape<T>& tape = *x.tape;
  if (gain.tape != x.tape || bias.tape != x.tape) throw std::invalid_argument("ad: layer_norm: Vars on different tapes");
  const MatrixT<T>& xv = tape.value(x.id);
  const MatrixT<T>& gv = tape.value(gain.id);
  const MatrixT<T>& bv = tape.value(bias.id);
  if (gv.rows() != 1 || gv.cols() != xv.cols() || bv.rows() != 1 || bv.cols() != xv.cols())
    throw std::invalid_argument("ad: layer_norm: gain and bias must be 1 x cols(x)");
  detail::Node<T>& n = tape.push_node(&layer_norm_backward<T>, {x.id, gain.id, bias.id});
  n.value.resize(xv.rows(), xv.cols());
  const T inv_cols = T(1) / static_cast<T>(xv.cols());
  const auto g_row = gv.row(0).array();
  const auto b_row = bv.row(0).array();
  if (!n.requires_grad) {
    // No backward (target networks, actors): one write pass, no xhat kept.
    detail::parallel_rows(xv.rows(), xv.cols(), [&](Index s, Index c) {
      for (Index i = s; i < s + c; ++i) {
        const auto row = xv.row(i).array();
        const T mu = row.sum() * inv_cols;
        const T rstd = T(1) / std::sqrt((row - mu).square().sum() * inv_cols + eps);
        n.value.row(i).array() = (row - mu) * (rstd * g_row) + b_row;
      }
    });
    return tape.last();
  }
  n.aux.resize(xv.rows(), xv.cols());  // xhat
  n.aux2.resize(xv.rows(), 1);         // 1 / sqrt(var + eps)
  detail::parallel_rows(xv.rows(), xv.cols(), [&](Index s, Index c) {
    for (Index i = s; i < s + c; ++i) {
      const T mu = xv.row(i).sum() * inv_cols;
      n.aux.row(i).array() = xv.row(i).array() - mu;
      const T var = n.aux.row(i).squaredNorm() * inv_cols;
      const T rstd = T(1) / std::sqrt(var + eps);
      n.aux2(i, 0) = rstd;
      n.aux.row(i) *= rstd;
      n.value.row(i).array() = n.aux.row(i).array() * g_row + b_row;
    }
  });
  return tape.last();
}

template BasicVar<float> layer_norm(BasicVar<float>, BasicVar<float>, BasicVar<float>, float);
template BasicVar<double> layer_norm(BasicVar<double>, BasicVar<double>, BasicVar<double>, double);

}  // namespace ho2
