// Elementwise unary ops. Each op is a tag with its forward expression f(x) and the
// backward product df(x, y, g) = g * dy/dx, written with the cheapest of x and y.
#include "ho2/ad/ops.hpp"
#include "ho2/ad/parallel.hpp"

#include "elu.hpp"
#include "tanh.hpp"

namespace ho2 {
namespace {

template <class A>
using Scalar = typename A::Scalar;

struct ExpOp {
  template <class X> static auto f(const X& x) { return x.exp(); }
  template <class X, class Y, class G> static auto df(const X&, const Y& y, const G& g) { return g * y; }
};
struct LogOp {
  template <class X> static auto f(const X& x) { return x.log(); }
  template <class X, class Y, class G> static auto df(const X& x, const Y&, const G& g) { return g / x; }
};
struct TanhOp {
  // Over contiguous entries: the chosen kernels' tanh in single precision (tanh.hpp,
  // the same values as layer_norm_tanh's), Eigen's in double.
  template <class T> static void entries(const T* x, T* y, Eigen::Index n) { detail::tanh(x, y, n); }
  template <class X, class Y, class G> static auto df(const X&, const Y& y, const G& g) {
    return g * (Scalar<Y>(1) - y.square());
  }
};
struct EluOp {
  // x for x > 0, exp(x) - 1 otherwise, over contiguous entries (elu.hpp: the chosen
  // kernels' elu, the same values as linear_elu's fused epilogue); derivative
  // exp(min(x, 0)), branch-free so that it vectorises (select() and expm1() both fall
  // back to scalar code, ~30x slower).
  template <class T> static void entries(const T* x, T* y, Eigen::Index n) { detail::elu(x, y, n); }
  template <class X, class Y, class G> static auto df(const X& x, const Y&, const G& g) {
    return g * x.min(Scalar<X>(0)).exp();
  }
};
struct ReluOp {
  template <class X> static auto f(const X& x) { return x.max(Scalar<X>(0)); }
  template <class X, class Y, class G> static auto df(const X& x, const Y&, const G& g) {
    return (x > Scalar<X>(0)).select(g, Scalar<G>(0));
  }
};
struct SoftplusOp {
  // max(x, 0) + log1p(e^-|x|): no overflow for large |x|.
  template <class X> static auto f(const X& x) { return x.max(Scalar<X>(0)) + (-x.abs()).exp().log1p(); }
  template <class X, class Y, class G> static auto df(const X& x, const Y&, const G& g) { return g * x.logistic(); }
};
struct SigmoidOp {
  template <class X> static auto f(const X& x) { return x.logistic(); }
  template <class X, class Y, class G> static auto df(const X&, const Y& y, const G& g) {
    return g * y * (Scalar<Y>(1) - y);
  }
};
struct LogSigmoidOp {
  template <class X> static auto f(const X& x) { return x.min(Scalar<X>(0)) - (-x.abs()).exp().log1p(); }
  template <class X, class Y, class G> static auto df(const X& x, const Y&, const G& g) { return g * (-x).logistic(); }
};
struct SquareOp {
  template <class X> static auto f(const X& x) { return x.square(); }
  template <class X, class Y, class G> static auto df(const X& x, const Y&, const G& g) {
    return Scalar<X>(2) * g * x;
  }
};
struct SqrtOp {
  template <class X> static auto f(const X& x) { return x.sqrt(); }
  template <class X, class Y, class G> static auto df(const X&, const Y& y, const G& g) {
    return g / (Scalar<Y>(2) * y);
  }
};

template <class T, class Op>
void unary_backward(BasicTape<T>& tape, int id) {
  const TapeNode<T>& n = tape.node(id);
  const int in = n.inputs[0];
  if (!tape.node(in).requires_grad) return;
  const MatrixT<T>& x = tape.value(in);
  bool first = false;
  MatrixT<T>& gx = tape.grad_buffer(in, first);
  parallel_rows(x.rows(), x.cols(), [&](Eigen::Index b, Eigen::Index c) {
    const auto d = Op::df(x.middleRows(b, c).array(), n.value.middleRows(b, c).array(), n.grad.middleRows(b, c).array());
    if (first)
      gx.middleRows(b, c).array() = d;
    else
      gx.middleRows(b, c).array() += d;
  });
}

template <class T, class Op>
BasicVar<T> unary(BasicVar<T> x) {
  BasicTape<T>& tape = *x.tape;
  TapeNode<T>& n = tape.push_node(&unary_backward<T, Op>, {x.id});
  const MatrixT<T>& xv = tape.value(x.id);
  n.value.resize(xv.rows(), xv.cols());
  parallel_rows(xv.rows(), xv.cols(), [&](Eigen::Index b, Eigen::Index c) {
    if constexpr (requires { Op::entries(xv.data(), n.value.data(), c); })
      Op::entries(xv.data() + b * xv.cols(), n.value.data() + b * xv.cols(), c * xv.cols());
    else
      n.value.middleRows(b, c).array() = Op::f(xv.middleRows(b, c).array());
  });
  return tape.last();
}

template <class T>
void affine_backward(BasicTape<T>& tape, int id) {
  const TapeNode<T>& n = tape.node(id);
  const int in = n.inputs[0];
  if (!tape.node(in).requires_grad) return;
  MatrixT<T>& gx = tape.grad_buffer(in);
  parallel_rows(gx.rows(), gx.cols(), [&](Eigen::Index b, Eigen::Index c) {
    gx.middleRows(b, c) += n.s0 * n.grad.middleRows(b, c);
  });
}

}  // namespace

template <class T> BasicVar<T> exp(BasicVar<T> x) { return unary<T, ExpOp>(x); }
template <class T> BasicVar<T> log(BasicVar<T> x) { return unary<T, LogOp>(x); }
template <class T> BasicVar<T> tanh(BasicVar<T> x) { return unary<T, TanhOp>(x); }
template <class T> BasicVar<T> elu(BasicVar<T> x) { return unary<T, EluOp>(x); }
template <class T> BasicVar<T> relu(BasicVar<T> x) { return unary<T, ReluOp>(x); }
template <class T> BasicVar<T> softplus(BasicVar<T> x) { return unary<T, SoftplusOp>(x); }
template <class T> BasicVar<T> sigmoid(BasicVar<T> x) { return unary<T, SigmoidOp>(x); }
template <class T> BasicVar<T> log_sigmoid(BasicVar<T> x) { return unary<T, LogSigmoidOp>(x); }
template <class T> BasicVar<T> square(BasicVar<T> x) { return unary<T, SquareOp>(x); }
template <class T> BasicVar<T> sqrt(BasicVar<T> x) { return unary<T, SqrtOp>(x); }

template <class T>
BasicVar<T> affine(BasicVar<T> x, ScalarOf<T> alpha, ScalarOf<T> beta) {
  BasicTape<T>& tape = *x.tape;
  TapeNode<T>& n = tape.push_node(&affine_backward<T>, {x.id});
  n.s0 = alpha;
  const MatrixT<T>& xv = tape.value(x.id);
  n.value.resize(xv.rows(), xv.cols());
  parallel_rows(xv.rows(), xv.cols(), [&](Eigen::Index b, Eigen::Index c) {
    n.value.middleRows(b, c).array() = alpha * xv.middleRows(b, c).array() + beta;
  });
  return tape.last();
}

#define HO2_INSTANTIATE(T)                                          \
  template BasicVar<T> exp(BasicVar<T>);                            \
  template BasicVar<T> log(BasicVar<T>);                            \
  template BasicVar<T> tanh(BasicVar<T>);                           \
  template BasicVar<T> elu(BasicVar<T>);                            \
  template BasicVar<T> relu(BasicVar<T>);                           \
  template BasicVar<T> softplus(BasicVar<T>);                       \
  template BasicVar<T> sigmoid(BasicVar<T>);                        \
  template BasicVar<T> log_sigmoid(BasicVar<T>);                    \
  template BasicVar<T> square(BasicVar<T>);                         \
  template BasicVar<T> sqrt(BasicVar<T>);                           \
  template BasicVar<T> affine(BasicVar<T>, ScalarOf<T>, ScalarOf<T>);
HO2_INSTANTIATE(float)
HO2_INSTANTIATE(double)
#undef HO2_INSTANTIATE

}  // namespace ho2
