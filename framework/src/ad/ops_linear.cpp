// Matrix product, bias add, the fused dense layer and transpose. Products go through
// detail::gemm (ho2/ad/gemm.hpp), which writes into the node's buffers directly.
#include "elu_gradient.hpp"
#include "ho2/ad/gemm.hpp"
#include "ho2/ad/ops.hpp"
#include "ho2/ad/parallel.hpp"

#include <stdexcept>
#include <string>

namespace ho2 {
namespace {

using detail::Op;
using detail::view;

// Gradients of y = a b (inputs 0 and 1 of node n) for the gradient g at y:
// da += g b^T, db += a^T g.
template <class T>
void product_backward(BasicTape<T>& tape, const TapeNode<T>& n, const MatrixT<T>& g) {
  const int a = n.inputs[0], b = n.inputs[1];
  bool first = false;
  if (tape.node(a).requires_grad) {
    MatrixT<T>& ga = tape.grad_buffer(a, first);
    detail::gemm(view(g), Op::kNone, view(tape.value(b)), Op::kTranspose, view(ga), !first);
  }
  if (tape.node(b).requires_grad) {
    MatrixT<T>& gb = tape.grad_buffer(b, first);
    detail::gemm(view(tape.value(a)), Op::kTranspose, view(g), Op::kNone, view(gb), !first);
  }
}

template <class T>
void matmul_backward(BasicTape<T>& tape, int id) {
  const TapeNode<T>& n = tape.node(id);
  product_backward(tape, n, n.grad);
}

template <class T>
void add_bias_backward(BasicTape<T>& tape, int id) {
  const TapeNode<T>& n = tape.node(id);
  const int x = n.inputs[0], b = n.inputs[1];
  if (tape.node(x).requires_grad) {
    MatrixT<T>& gx = tape.grad_buffer(x);
    parallel_rows(gx.rows(), gx.cols(), [&](Eigen::Index s, Eigen::Index c) {
      gx.middleRows(s, c) += n.grad.middleRows(s, c);
    });
  }
  if (tape.node(b).requires_grad) tape.grad_buffer(b) += n.grad.colwise().sum();
}

// db for the gradient g at x W + b: column sums of g for a bias row, g itself for a
// bias matrix (one bias row per row of x).
template <class T>
void bias_backward(BasicTape<T>& tape, int b, const MatrixT<T>& g) {
  if (!tape.node(b).requires_grad) return;
  MatrixT<T>& gb = tape.grad_buffer(b);
  if (gb.rows() == 1 && g.rows() != 1)
    gb += g.colwise().sum();
  else
    gb += g;
}

// Gradients of y = x W + b: dx = g W^T, dW = x^T g, db as bias_backward.
template <class T>
void linear_backward(BasicTape<T>& tape, int id) {
  const TapeNode<T>& n = tape.node(id);
  product_backward(tape, n, n.grad);
  bias_backward(tape, n.inputs[2], n.grad);
}

// y = elu(x W + b) keeps only y: aux gets the gradient at the pre-activation.
template <class T>
void linear_elu_backward(BasicTape<T>& tape, int id) {
  TapeNode<T>& n = tape.node(id);
  detail::elu_input_gradient(n, n.aux);
  product_backward(tape, n, n.aux);
  bias_backward(tape, n.inputs[2], n.aux);
}

template <class T>
void transpose_backward(BasicTape<T>& tape, int id) {
  const TapeNode<T>& n = tape.node(id);
  if (tape.node(n.inputs[0]).requires_grad) tape.grad_buffer(n.inputs[0]) += n.grad.transpose();
}

}  // namespace

template <class T>
BasicVar<T> matmul(BasicVar<T> a, BasicVar<T> b) {
  BasicTape<T>& tape = *a.tape;
  if (b.tape != a.tape) throw std::invalid_argument("ad: matmul: Vars on different tapes");
  const MatrixT<T>& av = tape.value(a.id);
  const MatrixT<T>& bv = tape.value(b.id);
  if (av.cols() != bv.rows()) throw std::invalid_argument("ad: matmul: inner dimensions differ");
  TapeNode<T>& n = tape.push_node(&matmul_backward<T>, {a.id, b.id});
  n.value.resize(av.rows(), bv.cols());
  detail::gemm(view(av), Op::kNone, view(bv), Op::kNone, view(n.value), false);
  return tape.last();
}

template <class T>
BasicVar<T> add_bias(BasicVar<T> x, BasicVar<T> b) {
  BasicTape<T>& tape = *x.tape;
  if (b.tape != x.tape) throw std::invalid_argument("ad: add_bias: Vars on different tapes");
  const MatrixT<T>& xv = tape.value(x.id);
  const MatrixT<T>& bv = tape.value(b.id);
  if (bv.rows() != 1 || bv.cols() != xv.cols()) throw std::invalid_argument("ad: add_bias: bias must be 1 x cols(x)");
  TapeNode<T>& n = tape.push_node(&add_bias_backward<T>, {x.id, b.id});
  n.value.resize(xv.rows(), xv.cols());
  parallel_rows(xv.rows(), xv.cols(), [&](Eigen::Index s, Eigen::Index c) {
    n.value.middleRows(s, c) = xv.middleRows(s, c).rowwise() + bv.row(0);
  });
  return tape.last();
}

namespace {

// The checks of x W + b; returns the bias stride for detail::gemm (0: a bias row).
template <class T>
Eigen::Index checked_dense(BasicVar<T> x, BasicVar<T> w, BasicVar<T> b, const char* name) {
  const BasicTape<T>& tape = *x.tape;
  if (w.tape != x.tape || b.tape != x.tape) throw std::invalid_argument(std::string("ad: ") + name + ": Vars on different tapes");
  const MatrixT<T>& xv = tape.value(x.id);
  const MatrixT<T>& wv = tape.value(w.id);
  const MatrixT<T>& bv = tape.value(b.id);
  if (xv.cols() != wv.rows()) throw std::invalid_argument(std::string("ad: ") + name + ": inner dimensions differ");
  if ((bv.rows() != 1 && bv.rows() != xv.rows()) || bv.cols() != wv.cols())
    throw std::invalid_argument(std::string("ad: ") + name + ": bias must be 1 x cols(w) or rows(x) x cols(w)");
  return bv.rows() == 1 && xv.rows() != 1 ? 0 : bv.cols();
}

// x W + b, with the epilogue applied as the product is stored (one output pass).
template <class T>
BasicVar<T> dense(BasicVar<T> x, BasicVar<T> w, BasicVar<T> b, detail::Epilogue epilogue,
                  BackwardFn<T> backward, const char* name) {
  const Eigen::Index bias_stride = checked_dense(x, w, b, name);
  BasicTape<T>& tape = *x.tape;
  const MatrixT<T>& xv = tape.value(x.id);
  const MatrixT<T>& wv = tape.value(w.id);
  TapeNode<T>& n = tape.push_node(backward, {x.id, w.id, b.id});
  n.value.resize(xv.rows(), wv.cols());
  detail::gemm(view(xv), Op::kNone, view(wv), Op::kNone, view(n.value), false, tape.value(b.id).data(), epilogue,
               bias_stride);
  return tape.last();
}

}  // namespace

template <class T>
BasicVar<T> linear(BasicVar<T> x, BasicVar<T> w, BasicVar<T> b) {
  return dense(x, w, b, detail::Epilogue::kNone, &linear_backward<T>, "linear");
}

template <class T>
BasicVar<T> linear_elu(BasicVar<T> x, BasicVar<T> w, BasicVar<T> b) {
  return dense(x, w, b, detail::Epilogue::kElu, &linear_elu_backward<T>, "linear_elu");
}

template <class T>
BasicVar<T> linear_elu_head(BasicVar<T> x, BasicVar<T> w, BasicVar<T> b, BasicVar<T> head_weight,
                            BasicVar<T> head_bias, std::span<const int> head) {
  BasicTape<T>& tape = *x.tape;
  for (BasicVar<T> v : {x, w, b, head_weight, head_bias})
    if (v.tape != x.tape) throw std::invalid_argument("ad: linear_elu_head: Vars on different tapes");
  if (tape.requires_grad(x) || tape.requires_grad(w) || tape.requires_grad(b) || tape.requires_grad(head_weight) ||
      tape.requires_grad(head_bias))
    return multi_head_linear(linear_elu(x, w, b), head_weight, head_bias, head);
  const Eigen::Index bias_stride = checked_dense(x, w, b, "linear_elu_head");
  const MatrixT<T>& xv = tape.value(x.id);
  const MatrixT<T>& wv = tape.value(w.id);
  const MatrixT<T>& hw = tape.value(head_weight.id);
  const MatrixT<T>& hb = tape.value(head_bias.id);
  const Eigen::Index heads = hb.rows();
  if (hb.cols() != 1 || hw.cols() != 1 || hw.rows() != heads * wv.cols())
    throw std::invalid_argument("ad: linear_elu_head: head_weight must be (H * cols(w)) x 1 with head_bias H x 1");
  if (static_cast<Eigen::Index>(head.size()) != xv.rows())
    throw std::invalid_argument("ad: linear_elu_head: one head per row needed");
  for (int h : head)
    if (h < 0 || h >= heads) throw std::invalid_argument("ad: linear_elu_head: head index out of range");
  TapeNode<T>& n = tape.push_node(nullptr, {x.id, w.id, b.id, head_weight.id, head_bias.id});
  n.aux.resize(xv.rows(), wv.cols());  // the hidden layer's buffer; its final entries are not written
  n.value.resize(xv.rows(), 1);
  const detail::RowDot<T> dot{hw.data(), wv.cols(), hb.data(), heads > 1 ? head.data() : nullptr, n.value.data()};
  detail::gemm(view(xv), Op::kNone, view(wv), Op::kNone, view(n.aux), false, tape.value(b.id).data(),
               detail::Epilogue::kElu, bias_stride, &dot);
  return tape.last();
}

template <class T>
BasicVar<T> transpose(BasicVar<T> x) {
  BasicTape<T>& tape = *x.tape;
  TapeNode<T>& n = tape.push_node(&transpose_backward<T>, {x.id});
  n.value = tape.value(x.id).transpose();
  return tape.last();
}

#define HO2_INSTANTIATE(T)                                   \
  template BasicVar<T> matmul(BasicVar<T>, BasicVar<T>);     \
  template BasicVar<T> add_bias(BasicVar<T>, BasicVar<T>);   \
  template BasicVar<T> linear(BasicVar<T>, BasicVar<T>, BasicVar<T>); \
  template BasicVar<T> linear_elu(BasicVar<T>, BasicVar<T>, BasicVar<T>); \
  template BasicVar<T> linear_elu_head(BasicVar<T>, BasicVar<T>, BasicVar<T>, BasicVar<T>, BasicVar<T>, std::span<const int>); \
  template BasicVar<T> transpose(BasicVar<T>);
HO2_INSTANTIATE(float)
HO2_INSTANTIATE(double)
#undef HO2_INSTANTIATE

}  // namespace ho2
