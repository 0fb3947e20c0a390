// Fused per-row layer norm, alone or followed by tanh (the torsos' first layer,
// seed Table 3). One node instead of five (six) keeps the (R x C) passes over a
// large batch to one forward and two backward.
#include "ho2/ad/ops.hpp"
#include "ho2/ad/parallel.hpp"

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
  detail::Node<T>& n = tape.node(id);
  const int x = n.inputs[0], gain = n.inputs[1], bias = n.inputs[2];
  const MatrixT<T>& xhat = n.aux;
  if (n.i0 != 0) {
    n.aux3.resize(n.grad.rows(), n.grad.cols());
    detail::parallel_rows(n.grad.rows(), n.grad.cols(), [&](Index s, Index c) {
      n.aux3.middleRows(s, c).array() =
          n.grad.middleRows(s, c).array() * (T(1) - n.value.middleRows(s, c).array().square());
    });
  }
  const MatrixT<T>& dy = n.i0 != 0 ? n.aux3 : n.grad;
  if (tape.node(gain).requires_grad) tape.grad_buffer(gain) += (dy.array() * xhat.array()).colwise().sum().matrix();
  if (tape.node(bias).requires_grad) tape.grad_buffer(bias) += dy.colwise().sum();
  if (!tape.node(x).requires_grad) return;
  MatrixT<T>& gx = tape.grad_buffer(x);
  const auto g_row = tape.value(gain).row(0).array();
  const T inv_cols = T(1) / static_cast<T>(xhat.cols());
  detail::parallel_rows(xhat.rows(), xhat.cols(), [&](Index s, Index c) {
    for (Index i = s; i < s + c; ++i) {
      const auto dxhat = dy.row(i).array() * g_row;
      const T mean_d = dxhat.sum() * inv_cols;
      const T mean_dx = (dxhat * xhat.row(i).array()).sum() * inv_cols;
      gx.row(i).array() += n.aux2(i, 0) * (dxhat - mean_d - xhat.row(i).array() * mean_dx);
    }
  });
}

template <class T>
BasicVar<T> layer_norm_node(BasicVar<T> x, BasicVar<T> gain, BasicVar<T> bias, T eps, bool then_tanh) {
  BasicTape<T>& tape = *x.tape;
  if (gain.tape != x.tape || bias.tape != x.tape) throw std::invalid_argument("ad: layer_norm: Vars on different tapes");
  const MatrixT<T>& xv = tape.value(x.id);
  const MatrixT<T>& gv = tape.value(gain.id);
  const MatrixT<T>& bv = tape.value(bias.id);
  if (gv.rows() != 1 || gv.cols() != xv.cols() || bv.rows() != 1 || bv.cols() != xv.cols())
    throw std::invalid_argument("ad: layer_norm: gain and bias must be 1 x cols(x)");
  detail::Node<T>& n = tape.push_node(&layer_norm_backward<T>, {x.id, gain.id, bias.id});
  n.i0 = then_tanh ? 1 : 0;
  n.value.resize(xv.rows(), xv.cols());
  const T inv_cols = T(1) / static_cast<T>(xv.cols());
  const auto g_row = gv.row(0).array();
  const auto b_row = bv.row(0).array();
  auto finish = [&](Index i, const auto& affine) {
    if (then_tanh)
      n.value.row(i).array() = affine.tanh();
    else
      n.value.row(i).array() = affine;
  };
  // Row statistics first, for all rows of a block, then the outputs: each row's two
  // reductions are a chain of dependent adds, and rows taken one at a time left
  // those chains exposed (a third of this op's time).
  n.aux2.resize(xv.rows(), 2);  // rstd (read by the backward), mean
  auto statistics = [&](Index s, Index c) {
    for (Index i = s; i < s + c; ++i) n.aux2(i, 1) = xv.row(i).sum() * inv_cols;
    for (Index i = s; i < s + c; ++i)
      n.aux2(i, 0) = T(1) / std::sqrt((xv.row(i).array() - n.aux2(i, 1)).square().sum() * inv_cols + eps);
  };
  if (!n.requires_grad) {
    // No backward (target networks, actors): one write pass, no xhat kept.
    detail::parallel_rows(xv.rows(), xv.cols(), [&](Index s, Index c) {
      statistics(s, c);
      for (Index i = s; i < s + c; ++i)
        finish(i, (xv.row(i).array() - n.aux2(i, 1)) * (n.aux2(i, 0) * g_row) + b_row);
    });
    return tape.last();
  }
  n.aux.resize(xv.rows(), xv.cols());
  detail::parallel_rows(xv.rows(), xv.cols(), [&](Index s, Index c) {
    statistics(s, c);
    for (Index i = s; i < s + c; ++i) {
      n.aux.row(i).array() = (xv.row(i).array() - n.aux2(i, 1)) * n.aux2(i, 0);
      finish(i, n.aux.row(i).array() * g_row + b_row);
    }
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
