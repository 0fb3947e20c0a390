// Broadcasting elementwise binary ops. Same-shape operands take a single parallel
// pass; broadcast operands are expanded row by row (rows are contiguous), and their
// gradients are summed back over the broadcast dimensions.
#include "ho2/ad/ops.hpp"
#include "ho2/ad/parallel.hpp"

#include <stdexcept>
#include <string>

namespace ho2 {
namespace {

using Eigen::Index;

struct AddOp {
  template <class A, class B> static auto f(const A& a, const B& b) { return a + b; }
};
struct SubOp {
  template <class A, class B> static auto f(const A& a, const B& b) { return a - b; }
};
struct MulOp {
  template <class A, class B> static auto f(const A& a, const B& b) { return a * b; }
};
struct DivOp {
  template <class A, class B> static auto f(const A& a, const B& b) { return a / b; }
};

Index broadcast_dim(Index a, Index b, const char* op) {
  if (a == b || b == 1) return a;
  if (a == 1) return b;
  throw std::invalid_argument(std::string("ad: ") + op + ": shapes do not broadcast");
}

// out = Op(a, b) with a and b broadcast to out's shape.
template <class Op, class T>
void broadcast_apply(const MatrixT<T>& a, const MatrixT<T>& b, MatrixT<T>& out) {
  const Index rows = out.rows(), cols = out.cols();
  if (a.rows() == rows && a.cols() == cols && b.rows() == rows && b.cols() == cols) {
    parallel_rows(rows, cols, [&](Index s, Index c) {
      out.middleRows(s, c).array() = Op::f(a.middleRows(s, c).array(), b.middleRows(s, c).array());
    });
    return;
  }
  for (Index i = 0; i < rows; ++i) {
    const Index ia = a.rows() == 1 ? 0 : i;
    const Index ib = b.rows() == 1 ? 0 : i;
    auto o = out.row(i).array();
    if (a.cols() == cols && b.cols() == cols)
      o = Op::f(a.row(ia).array(), b.row(ib).array());
    else if (a.cols() == cols)
      o = Op::f(a.row(ia).array(), b(ib, 0));
    else if (b.cols() == cols)
      o = Op::f(a(ia, 0), b.row(ib).array());
    else
      o.setConstant(Op::f(a(ia, 0), b(ib, 0)));
  }
}

// acc += sign * term summed down to acc's (broadcast) shape.
template <class T>
void accumulate_reduced(const MatrixT<T>& term, MatrixT<T>& acc, T sign) {
  if (acc.rows() == term.rows() && acc.cols() == term.cols())
    acc += sign * term;
  else if (acc.rows() == 1 && acc.cols() == term.cols())
    acc += sign * term.colwise().sum();
  else if (acc.cols() == 1 && acc.rows() == term.rows())
    acc += sign * term.rowwise().sum();
  else
    acc(0, 0) += sign * term.sum();
}

template <class T>
bool same_shape(const MatrixT<T>& a, const MatrixT<T>& b) {
  return a.rows() == b.rows() && a.cols() == b.cols();
}

template <class T>
void add_sub_backward(BasicTape<T>& tape, int id) {
  const TapeNode<T>& n = tape.node(id);
  const T sign_b = n.s0;
  if (tape.node(n.inputs[0]).requires_grad) accumulate_reduced(n.grad, tape.grad_buffer(n.inputs[0]), T(1));
  if (tape.node(n.inputs[1]).requires_grad) accumulate_reduced(n.grad, tape.grad_buffer(n.inputs[1]), sign_b);
}

// d(a*b)/da = b, d(a*b)/db = a.
template <class T>
void mul_backward(BasicTape<T>& tape, int id) {
  TapeNode<T>& n = tape.node(id);
  for (int k = 0; k < 2; ++k) {
    const int in = n.inputs[k];
    if (!tape.node(in).requires_grad) continue;
    const MatrixT<T>& other = tape.value(n.inputs[1 - k]);
    MatrixT<T>& acc = tape.grad_buffer(in);
    if (same_shape(acc, n.grad) && same_shape(other, n.grad)) {
      parallel_rows(acc.rows(), acc.cols(), [&](Index s, Index c) {
        acc.middleRows(s, c).array() += n.grad.middleRows(s, c).array() * other.middleRows(s, c).array();
      });
    } else {
      n.aux.resize(n.grad.rows(), n.grad.cols());
      broadcast_apply<MulOp>(n.grad, other, n.aux);
      accumulate_reduced(n.aux, acc, T(1));
    }
  }
}

// d(a/b)/da = 1/b, d(a/b)/db = -(a/b)/b.
template <class T>
void div_backward(BasicTape<T>& tape, int id) {
  TapeNode<T>& n = tape.node(id);
  const MatrixT<T>& b = tape.value(n.inputs[1]);
  n.aux.resize(n.grad.rows(), n.grad.cols());
  if (tape.node(n.inputs[0]).requires_grad) {
    broadcast_apply<DivOp>(n.grad, b, n.aux);
    accumulate_reduced(n.aux, tape.grad_buffer(n.inputs[0]), T(1));
  }
  if (tape.node(n.inputs[1]).requires_grad) {
    n.aux2.resize(n.grad.rows(), n.grad.cols());
    n.aux2.array() = n.grad.array() * n.value.array();
    broadcast_apply<DivOp>(n.aux2, b, n.aux);
    accumulate_reduced(n.aux, tape.grad_buffer(n.inputs[1]), T(-1));
  }
}

template <class Op, class T>
BasicVar<T> binary(BasicVar<T> a, BasicVar<T> b, BackwardFn<T> fn, const char* name, T s0) {
  BasicTape<T>& tape = *a.tape;
  if (b.tape != a.tape) throw std::invalid_argument(std::string("ad: ") + name + ": Vars on different tapes");
  const MatrixT<T>& av = tape.value(a.id);
  const MatrixT<T>& bv = tape.value(b.id);
  const Index rows = broadcast_dim(av.rows(), bv.rows(), name);
  const Index cols = broadcast_dim(av.cols(), bv.cols(), name);
  TapeNode<T>& n = tape.push_node(fn, {a.id, b.id});
  n.s0 = s0;
  n.value.resize(rows, cols);
  broadcast_apply<Op>(av, bv, n.value);
  return tape.last();
}

}  // namespace

template <class T>
BasicVar<T> add(BasicVar<T> a, BasicVar<T> b) {
  return binary<AddOp>(a, b, &add_sub_backward<T>, "add", T(1));
}
template <class T>
BasicVar<T> sub(BasicVar<T> a, BasicVar<T> b) {
  return binary<SubOp>(a, b, &add_sub_backward<T>, "sub", T(-1));
}
template <class T>
BasicVar<T> mul(BasicVar<T> a, BasicVar<T> b) {
  return binary<MulOp>(a, b, &mul_backward<T>, "mul", T(0));
}
template <class T>
BasicVar<T> div(BasicVar<T> a, BasicVar<T> b) {
  return binary<DivOp>(a, b, &div_backward<T>, "div", T(0));
}

#define HO2_INSTANTIATE(T)                                \
  template BasicVar<T> add(BasicVar<T>, BasicVar<T>);     \
  template BasicVar<T> sub(BasicVar<T>, BasicVar<T>);     \
  template BasicVar<T> mul(BasicVar<T>, BasicVar<T>);     \
  template BasicVar<T> div(BasicVar<T>, BasicVar<T>);
HO2_INSTANTIATE(float)
HO2_INSTANTIATE(double)
#undef HO2_INSTANTIATE

}  // namespace ho2
