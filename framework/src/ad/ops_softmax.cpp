// logsumexp, log_softmax and softmax along an axis. The kernels work on "lines"
// (rows of a view); Axis::Rows passes transposed views, so one code path serves both.
// A line that is entirely -inf (an impossible state in log-space recursions) gives
// logsumexp -inf, softmax 0 and log_softmax -inf.
#include "ho2/ad/ops.hpp"

#include <cmath>
#include <limits>

namespace ho2 {
namespace {

enum Kind : int { kLse = 0, kLogSoftmax = 1, kSoftmax = 2 };

// soft = softmax of each line of x; lse = log-sum-exp of each line (a column view).
template <class X, class S, class L>
void lines_softmax(const X& x, S&& soft, L&& lse) {
  using T = typename X::Scalar;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    T m = x.row(i).maxCoeff();
    if (!std::isfinite(m)) m = T(0);  // -inf line: shifting by 0 keeps exp() at 0, not NaN
    // -inf entries are set to 0 rather than left to exp(): Eigen's SSE2 exponential
    // clamps its argument and returns about 1e-308 for them.
    soft.row(i).array() = (x.row(i).array() == -std::numeric_limits<T>::infinity())
                              .select(T(0), (x.row(i).array() - m).exp());
    const T s = soft.row(i).sum();
    if (s > T(0)) {
      soft.row(i) /= s;
      lse(i, 0) = m + std::log(s);
    } else {
      soft.row(i).setZero();
      lse(i, 0) = -std::numeric_limits<T>::infinity();
    }
  }
}

template <class T>
void softmax_backward(BasicTape<T>& tape, int id) {
  const TapeNode<T>& n = tape.node(id);
  const int in = n.inputs[0];
  if (!tape.node(in).requires_grad) return;
  MatrixT<T>& gx_m = tape.grad_buffer(in);
  const bool rows_axis = n.i1 != 0;
  // Views in line orientation.
  auto run = [&](auto&& gx, const auto& g, const auto& soft, const auto& y) {
    for (Eigen::Index i = 0; i < gx.rows(); ++i) {
      switch (n.i0) {
        case kLse: gx.row(i) += g(i, 0) * soft.row(i); break;
        case kLogSoftmax: gx.row(i) += g.row(i) - g.row(i).sum() * soft.row(i); break;
        default: gx.row(i).array() += y.row(i).array() * (g.row(i).array() - g.row(i).dot(y.row(i))); break;
      }
    }
  };
  if (rows_axis)
    run(gx_m.transpose(), n.grad.transpose(), n.aux.transpose(), n.value.transpose());
  else
    run(gx_m, n.grad, n.aux, n.value);
}

template <class T>
BasicVar<T> softmax_family(BasicVar<T> x, Axis axis, int kind) {
  BasicTape<T>& tape = *x.tape;
  TapeNode<T>& n = tape.push_node(&softmax_backward<T>, {x.id});
  const MatrixT<T>& xv = tape.value(x.id);
  const bool rows_axis = axis == Axis::Rows;
  n.i0 = kind;
  n.i1 = rows_axis ? 1 : 0;
  n.aux.resize(xv.rows(), xv.cols());
  // aux2 holds the per-line logsumexp as a column (line orientation).
  n.aux2.resize(rows_axis ? xv.cols() : xv.rows(), 1);
  if (rows_axis)
    lines_softmax(xv.transpose(), n.aux.transpose(), n.aux2);
  else
    lines_softmax(xv, n.aux, n.aux2);
  switch (kind) {
    case kLse:
      if (rows_axis)
        n.value = n.aux2.transpose();
      else
        n.value = n.aux2;
      break;
    case kLogSoftmax:
      if (rows_axis)
        n.value = xv.rowwise() - n.aux2.transpose().row(0);
      else
        n.value = xv.colwise() - n.aux2.col(0);
      // -inf minus -inf would be NaN: an all -inf line stays -inf.
      for (Eigen::Index i = 0; i < n.aux2.rows(); ++i) {
        if (n.aux2(i, 0) != -std::numeric_limits<T>::infinity()) continue;
        if (rows_axis)
          n.value.col(i).setConstant(n.aux2(i, 0));
        else
          n.value.row(i).setConstant(n.aux2(i, 0));
      }
      break;
    default: n.value = n.aux; break;
  }
  return tape.last();
}

}  // namespace

template <class T> BasicVar<T> logsumexp(BasicVar<T> x, Axis axis) { return softmax_family(x, axis, kLse); }
template <class T> BasicVar<T> log_softmax(BasicVar<T> x, Axis axis) { return softmax_family(x, axis, kLogSoftmax); }
template <class T> BasicVar<T> softmax(BasicVar<T> x, Axis axis) { return softmax_family(x, axis, kSoftmax); }

#define HO2_INSTANTIATE(T)                                \
  template BasicVar<T> logsumexp(BasicVar<T>, Axis);      \
  template BasicVar<T> log_softmax(BasicVar<T>, Axis);    \
  template BasicVar<T> softmax(BasicVar<T>, Axis);
HO2_INSTANTIATE(float)
HO2_INSTANTIATE(double)
#undef HO2_INSTANTIATE

}  // namespace ho2
