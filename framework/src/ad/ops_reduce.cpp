// Sums and means, over everything or along one axis. A mean is a sum with a factor,
// so both share one node type.
#include "ho2/ad/ops.hpp"

namespace ho2 {
namespace {

enum Reduce : int { kAll = 0, kRows = 1, kCols = 2 };

template <class T>
void reduce_backward(BasicTape<T>& tape, int id) {
  const TapeNode<T>& n = tape.node(id);
  const int in = n.inputs[0];
  if (!tape.node(in).requires_grad) return;
  MatrixT<T>& gx = tape.grad_buffer(in);
  switch (n.i0) {
    case kAll: gx.array() += n.s0 * n.grad(0, 0); break;
    case kRows: gx.rowwise() += n.s0 * n.grad.row(0); break;
    default: gx.colwise() += n.s0 * n.grad.col(0); break;
  }
}

template <class T>
BasicVar<T> reduce(BasicVar<T> x, int mode, bool average) {
  BasicTape<T>& tape = *x.tape;
  TapeNode<T>& n = tape.push_node(&reduce_backward<T>, {x.id});
  const MatrixT<T>& xv = tape.value(x.id);
  n.i0 = mode;
  const Eigen::Index count = mode == kAll ? xv.size() : mode == kRows ? xv.rows() : xv.cols();
  n.s0 = average ? T(1) / static_cast<T>(count) : T(1);
  switch (mode) {
    case kAll: n.value.resize(1, 1); n.value(0, 0) = n.s0 * xv.sum(); break;
    case kRows: n.value.noalias() = n.s0 * xv.colwise().sum(); break;
    default: n.value.noalias() = n.s0 * xv.rowwise().sum(); break;
  }
  return tape.last();
}

int axis_mode(Axis axis) { return axis == Axis::Rows ? kRows : kCols; }

}  // namespace

template <class T> BasicVar<T> sum(BasicVar<T> x) { return reduce(x, kAll, false); }
template <class T> BasicVar<T> mean(BasicVar<T> x) { return reduce(x, kAll, true); }
template <class T> BasicVar<T> sum(BasicVar<T> x, Axis axis) { return reduce(x, axis_mode(axis), false); }
template <class T> BasicVar<T> mean(BasicVar<T> x, Axis axis) { return reduce(x, axis_mode(axis), true); }

#define HO2_INSTANTIATE(T)                          \
  template BasicVar<T> sum(BasicVar<T>);            \
  template BasicVar<T> mean(BasicVar<T>);           \
  template BasicVar<T> sum(BasicVar<T>, Axis);      \
  template BasicVar<T> mean(BasicVar<T>, Axis);
HO2_INSTANTIATE(float)
HO2_INSTANTIATE(double)
#undef HO2_INSTANTIATE

}  // namespace ho2
