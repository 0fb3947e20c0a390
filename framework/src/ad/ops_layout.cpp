// Layout ops: concatenation, slicing, the time-major segment views, reshape, gathers
// and stop-gradient. Backward rules copy or scatter-add gradient blocks.
#include "ho2/ad/ops.hpp"

#include <stdexcept>
#include <string>

namespace ho2 {
namespace {

using Eigen::Index;

void require(bool ok, const char* message) {
  if (!ok) throw std::invalid_argument(std::string("ad: ") + message);
}

// index holds the starting column (or row) of each input block.
template <class T>
void concat_backward(BasicTape<T>& tape, int id) {
  const TapeNode<T>& n = tape.node(id);
  const bool by_cols = n.i0 != 0;
  for (std::size_t k = 0; k < n.inputs.size(); ++k) {
    const int in = n.inputs[k];
    if (!tape.node(in).requires_grad) continue;
    MatrixT<T>& g = tape.grad_buffer(in);
    if (by_cols)
      g += n.grad.middleCols(n.index[k], g.cols());
    else
      g += n.grad.middleRows(n.index[k], g.rows());
  }
}

template <class T>
BasicVar<T> concat(std::span<const BasicVar<T>> xs, bool by_cols) {
  require(!xs.empty(), "concat: no inputs");
  BasicTape<T>& tape = *xs[0].tape;
  Index rows = 0, cols = 0;
  const Index fixed = by_cols ? xs[0].rows() : xs[0].cols();
  for (const BasicVar<T>& x : xs) {
    require((by_cols ? x.rows() : x.cols()) == fixed, by_cols ? "concat_cols: row counts differ" : "concat_rows: column counts differ");
    (by_cols ? cols : rows) += by_cols ? x.cols() : x.rows();
  }
  (by_cols ? rows : cols) = fixed;
  TapeNode<T>& n = tape.push_node(&concat_backward<T>, xs);
  n.i0 = by_cols ? 1 : 0;
  n.value.resize(rows, cols);
  Index offset = 0;
  for (const BasicVar<T>& x : xs) {
    const MatrixT<T>& v = tape.value(x.id);
    n.index.push_back(static_cast<int>(offset));
    if (!by_cols) n.value.middleRows(offset, v.rows()) = v;
    offset += by_cols ? v.cols() : v.rows();
  }
  if (by_cols) {
    // Row by row, each input's few columns copied in a plain loop: Eigen's
    // assignment to a column block of a row-major matrix costs several times more
    // when the blocks are narrow (the critic's [tanh(a), one-hot(o)] rows).
    for (std::size_t k = 0; k < xs.size(); ++k) {
      const MatrixT<T>& v = tape.value(xs[k].id);
      const T* in = v.data();
      T* out = n.value.data() + n.index[k];
      for (Index r = 0; r < rows; ++r, in += v.cols(), out += cols)
        for (Index c = 0; c < v.cols(); ++c) out[c] = in[c];
    }
  }
  return tape.last();
}

template <class T>
void slice_backward(BasicTape<T>& tape, int id) {
  const TapeNode<T>& n = tape.node(id);
  if (!tape.node(n.inputs[0]).requires_grad) return;
  MatrixT<T>& g = tape.grad_buffer(n.inputs[0]);
  if (n.i1 != 0)
    g.middleCols(n.i0, n.grad.cols()) += n.grad;
  else
    g.middleRows(n.i0, n.grad.rows()) += n.grad;
}

template <class T>
BasicVar<T> slice(BasicVar<T> x, int begin, int count, bool by_cols) {
  BasicTape<T>& tape = *x.tape;
  const int extent = by_cols ? x.cols() : x.rows();
  require(begin >= 0 && count >= 0 && begin + count <= extent, by_cols ? "slice_cols: range out of bounds" : "slice_rows: range out of bounds");
  TapeNode<T>& n = tape.push_node(&slice_backward<T>, {x.id});
  n.i0 = begin;
  n.i1 = by_cols ? 1 : 0;
  const MatrixT<T>& v = tape.value(x.id);
  if (by_cols)
    n.value = v.middleCols(begin, count);
  else
    n.value = v.middleRows(begin, count);
  return tape.last();
}

// Row-major storage: a reshape is the same buffer read with another shape.
template <class T>
void reshape_backward(BasicTape<T>& tape, int id) {
  const TapeNode<T>& n = tape.node(id);
  if (!tape.node(n.inputs[0]).requires_grad) return;
  MatrixT<T>& g = tape.grad_buffer(n.inputs[0]);
  Eigen::Map<MatrixT<T>>(g.data(), n.grad.rows(), n.grad.cols()) += n.grad;
}

template <class T>
void gather_rows_backward(BasicTape<T>& tape, int id) {
  const TapeNode<T>& n = tape.node(id);
  if (!tape.node(n.inputs[0]).requires_grad) return;
  MatrixT<T>& g = tape.grad_buffer(n.inputs[0]);
  for (std::size_t i = 0; i < n.index.size(); ++i) g.row(n.index[i]) += n.grad.row(static_cast<Index>(i));
}

template <class T>
void gather_entries_backward(BasicTape<T>& tape, int id) {
  const TapeNode<T>& n = tape.node(id);
  if (!tape.node(n.inputs[0]).requires_grad) return;
  MatrixT<T>& g = tape.grad_buffer(n.inputs[0]);
  for (std::size_t i = 0; i < n.index.size(); ++i) g(static_cast<Index>(i), n.index[i]) += n.grad(static_cast<Index>(i), 0);
}

}  // namespace

template <class T>
BasicVar<T> concat_cols(const std::vector<BasicVar<T>>& xs) {
  return concat<T>(std::span<const BasicVar<T>>(xs), true);
}
template <class T>
BasicVar<T> concat_cols(std::initializer_list<BasicVar<T>> xs) {
  return concat<T>(std::span<const BasicVar<T>>(xs.begin(), xs.size()), true);
}
template <class T>
BasicVar<T> concat_rows(const std::vector<BasicVar<T>>& xs) {
  return concat<T>(std::span<const BasicVar<T>>(xs), false);
}
template <class T>
BasicVar<T> concat_rows(std::initializer_list<BasicVar<T>> xs) {
  return concat<T>(std::span<const BasicVar<T>>(xs.begin(), xs.size()), false);
}
template <class T>
BasicVar<T> slice_cols(BasicVar<T> x, int begin, int count) {
  return slice(x, begin, count, true);
}
template <class T>
BasicVar<T> slice_rows(BasicVar<T> x, int begin, int count) {
  return slice(x, begin, count, false);
}
template <class T>
BasicVar<T> time_step(BasicVar<T> x, int t, int batch) {
  require(batch > 0 && x.rows() % batch == 0, "time_step: rows are not a multiple of batch");
  return slice(x, t * batch, batch, false);
}
template <class T>
BasicVar<T> stack_time(const std::vector<BasicVar<T>>& steps) {
  return concat<T>(std::span<const BasicVar<T>>(steps), false);
}

template <class T>
BasicVar<T> reshape(BasicVar<T> x, int rows, int cols) {
  BasicTape<T>& tape = *x.tape;
  const MatrixT<T>& v = tape.value(x.id);
  require(rows >= 0 && cols >= 0 && Index(rows) * cols == v.size(), "reshape: entry count differs");
  TapeNode<T>& n = tape.push_node(&reshape_backward<T>, {x.id});
  n.value = Eigen::Map<const MatrixT<T>>(v.data(), rows, cols);
  return tape.last();
}

template <class T>
BasicVar<T> gather_rows(BasicVar<T> x, std::span<const int> index) {
  BasicTape<T>& tape = *x.tape;
  const MatrixT<T>& v = tape.value(x.id);
  for (int i : index) require(i >= 0 && i < v.rows(), "gather_rows: index out of range");
  TapeNode<T>& n = tape.push_node(&gather_rows_backward<T>, {x.id});
  n.index.assign(index.begin(), index.end());
  n.value.resize(static_cast<Index>(index.size()), v.cols());
  for (std::size_t i = 0; i < index.size(); ++i) n.value.row(static_cast<Index>(i)) = v.row(index[i]);
  return tape.last();
}

template <class T>
BasicVar<T> gather_entries(BasicVar<T> x, std::span<const int> index) {
  BasicTape<T>& tape = *x.tape;
  const MatrixT<T>& v = tape.value(x.id);
  require(static_cast<Index>(index.size()) == v.rows(), "gather_entries: one index per row needed");
  for (int i : index) require(i >= 0 && i < v.cols(), "gather_entries: index out of range");
  TapeNode<T>& n = tape.push_node(&gather_entries_backward<T>, {x.id});
  n.index.assign(index.begin(), index.end());
  n.value.resize(v.rows(), 1);
  for (Index i = 0; i < v.rows(); ++i) n.value(i, 0) = v(i, index[static_cast<std::size_t>(i)]);
  return tape.last();
}

template <class T>
BasicVar<T> stop_gradient(BasicVar<T> x) {
  return x.tape->constant(x.tape->value(x));
}

template <class T>
BasicVar<T> one_hot(BasicTape<T>& tape, std::span<const int> index, int classes) {
  for (int i : index)
    if (i < 0 || i >= classes) throw std::invalid_argument("ad: one_hot: index out of range");
  TapeNode<T>& n = tape.push_node(nullptr, {});
  n.value.setZero(static_cast<Eigen::Index>(index.size()), classes);
  for (std::size_t r = 0; r < index.size(); ++r) n.value(static_cast<Eigen::Index>(r), index[r]) = T(1);
  return tape.last();
}

#define HO2_INSTANTIATE(T)                                                      \
  template BasicVar<T> concat_cols(const std::vector<BasicVar<T>>&);            \
  template BasicVar<T> concat_cols(std::initializer_list<BasicVar<T>>);         \
  template BasicVar<T> concat_rows(const std::vector<BasicVar<T>>&);            \
  template BasicVar<T> concat_rows(std::initializer_list<BasicVar<T>>);         \
  template BasicVar<T> slice_cols(BasicVar<T>, int, int);                       \
  template BasicVar<T> slice_rows(BasicVar<T>, int, int);                       \
  template BasicVar<T> time_step(BasicVar<T>, int, int);                        \
  template BasicVar<T> stack_time(const std::vector<BasicVar<T>>&);             \
  template BasicVar<T> reshape(BasicVar<T>, int, int);                          \
  template BasicVar<T> gather_rows(BasicVar<T>, std::span<const int>);          \
  template BasicVar<T> gather_entries(BasicVar<T>, std::span<const int>);       \
  template BasicVar<T> stop_gradient(BasicVar<T>);                              \
  template BasicVar<T> one_hot(BasicTape<T>&, std::span<const int>, int);
HO2_INSTANTIATE(float)
HO2_INSTANTIATE(double)
#undef HO2_INSTANTIATE

}  // namespace ho2
