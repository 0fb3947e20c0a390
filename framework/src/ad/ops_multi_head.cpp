// Per-row multi-head linear layer. Rows are grouped by head (a counting sort), each
// group runs as one GEMM against its head's weights, and results are scattered back:
// the cost is that of a single head, not H heads.
#include "ho2/ad/gemm.hpp"
#include "ho2/ad/ops.hpp"

#include <stdexcept>

namespace ho2 {
namespace {

using detail::Op;
using Eigen::Index;

// Rows [begin, begin + count) of m as a product operand.
template <class T>
detail::MatrixView<const T> rows_of(const MatrixT<T>& m, Index begin, Index count) {
  return {m.data() + begin * m.cols(), count, m.cols(), m.cols()};
}
template <class T>
detail::MatrixView<T> rows_of(MatrixT<T>& m, Index begin, Index count) {
  return {m.data() + begin * m.cols(), count, m.cols(), m.cols()};
}

// Node data: index = rows in head-grouped order, index2 = H + 1 group offsets,
// i0 = input width, i1 = 1 when the rows already come grouped (index is the
// identity: one head, or task blocks laid out one after another), in which case x,
// the outputs and the gradients are used in place. Otherwise aux = x rows in
// grouped order (kept for dW), and scratch of constant shape: aux3 = outputs
// (forward) or output gradients (backward) in grouped order, aux2 = dx in grouped
// order.
template <class T>
void multi_head_backward(BasicTape<T>& tape, int id) {
  TapeNode<T>& n = tape.node(id);
  const int x = n.inputs[0], w = n.inputs[1], b = n.inputs[2];
  const bool grouped = n.i1 != 0;
  const Index in = n.i0;
  const Index heads = static_cast<Index>(n.index2.size()) - 1;
  if (!grouped) {
    n.aux3.resize(n.grad.rows(), n.grad.cols());
    for (std::size_t k = 0; k < n.index.size(); ++k) n.aux3.row(static_cast<Index>(k)) = n.grad.row(n.index[k]);
    n.aux2.resize(n.aux.rows(), n.aux.cols());
  }
  const MatrixT<T>& xs = grouped ? tape.value(x) : n.aux;
  const MatrixT<T>& gys = grouped ? n.grad : n.aux3;
  const MatrixT<T>& wv = tape.value(w);
  for (Index h = 0; h < heads; ++h) {
    const Index begin = n.index2[static_cast<std::size_t>(h)];
    const Index count = n.index2[static_cast<std::size_t>(h) + 1] - begin;
    if (count == 0) continue;
    const auto gy = rows_of(gys, begin, count);
    if (tape.node(w).requires_grad)
      detail::gemm(rows_of(xs, begin, count), Op::kTranspose, gy, Op::kNone, rows_of(tape.grad_buffer(w), h * in, in),
                   true);
    if (tape.node(b).requires_grad) tape.grad_buffer(b).row(h) += gys.middleRows(begin, count).colwise().sum();
    if (!tape.node(x).requires_grad) continue;
    bool first = false;
    if (grouped) {
      // one head's rows are a block of x: the first writer of the whole gradient assigns
      MatrixT<T>& gx = tape.grad_buffer(x, first);
      const bool whole = begin == 0 && count == gx.rows();
      if (first && !whole) gx.setZero();
      detail::gemm(gy, Op::kNone, rows_of(wv, h * in, in), Op::kTranspose, rows_of(gx, begin, count), !(first && whole));
    } else {
      detail::gemm(gy, Op::kNone, rows_of(wv, h * in, in), Op::kTranspose, rows_of(n.aux2, begin, count), false);
    }
  }
  if (grouped || !tape.node(x).requires_grad) return;
  MatrixT<T>& gx = tape.grad_buffer(x);
  for (std::size_t k = 0; k < n.index.size(); ++k) gx.row(n.index[k]) += n.aux2.row(static_cast<Index>(k));
}

}  // namespace

template <class T>
BasicVar<T> multi_head_linear(BasicVar<T> x, BasicVar<T> weight, BasicVar<T> bias, std::span<const int> head) {
  BasicTape<T>& tape = *x.tape;
  if (weight.tape != x.tape || bias.tape != x.tape)
    throw std::invalid_argument("ad: multi_head_linear: Vars on different tapes");
  const MatrixT<T>& xv = tape.value(x.id);
  const MatrixT<T>& wv = tape.value(weight.id);
  const MatrixT<T>& bv = tape.value(bias.id);
  const Index rows = xv.rows(), in = xv.cols(), heads = bv.rows(), out = bv.cols();
  if (wv.rows() != heads * in || wv.cols() != out)
    throw std::invalid_argument("ad: multi_head_linear: weight must be (H * in) x out with bias H x out");
  if (static_cast<Index>(head.size()) != rows) throw std::invalid_argument("ad: multi_head_linear: one head per row needed");
  for (int h : head)
    if (h < 0 || h >= heads) throw std::invalid_argument("ad: multi_head_linear: head index out of range");

  TapeNode<T>& n = tape.push_node(&multi_head_backward<T>, {x.id, weight.id, bias.id});
  n.i0 = static_cast<int>(in);
  // Counting sort of rows by head.
  n.index2.assign(static_cast<std::size_t>(heads) + 1, 0);
  for (int h : head) ++n.index2[static_cast<std::size_t>(h) + 1];
  for (std::size_t h = 1; h < n.index2.size(); ++h) n.index2[h] += n.index2[h - 1];
  n.index.resize(head.size());
  {
    // index2 doubles as the fill cursor, then is restored to the group starts.
    for (std::size_t r = 0; r < head.size(); ++r)
      n.index[static_cast<std::size_t>(n.index2[static_cast<std::size_t>(head[r])]++)] = static_cast<int>(r);
    for (std::size_t h = n.index2.size() - 1; h > 0; --h) n.index2[h] = n.index2[h - 1];
    n.index2[0] = 0;
  }
  bool grouped = true;
  for (std::size_t k = 0; k < n.index.size() && grouped; ++k) grouped = n.index[k] == static_cast<int>(k);
  n.i1 = grouped ? 1 : 0;
  if (!grouped) {
    n.aux.resize(rows, in);
    for (Index k = 0; k < rows; ++k) n.aux.row(k) = xv.row(n.index[static_cast<std::size_t>(k)]);
  }
  const MatrixT<T>& xs = grouped ? xv : n.aux;
  MatrixT<T>& ys = grouped ? n.value : n.aux3;
  ys.resize(rows, out);
  for (Index h = 0; h < heads; ++h) {
    const Index begin = n.index2[static_cast<std::size_t>(h)];
    const Index count = n.index2[static_cast<std::size_t>(h) + 1] - begin;
    if (count == 0) continue;
    // bias row h + x W_h in one pass, as linear() computes it.
    detail::gemm(rows_of(xs, begin, count), Op::kNone, rows_of(wv, h * in, in), Op::kNone, rows_of(ys, begin, count),
                 false, bv.data() + h * out);
  }
  if (grouped) return tape.last();
  n.value.resize(rows, out);
  for (Index k = 0; k < rows; ++k) n.value.row(n.index[static_cast<std::size_t>(k)]) = n.aux3.row(k);
  return tape.last();
}

template BasicVar<float> multi_head_linear(BasicVar<float>, BasicVar<float>, BasicVar<float>, std::span<const int>);
template BasicVar<double> multi_head_linear(BasicVar<double>, BasicVar<double>, BasicVar<double>, std::span<const int>);

}  // namespace ho2
