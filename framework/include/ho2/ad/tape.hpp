#pragma once
// Reverse-mode automatic differentiation over batch-major Eigen matrices.
//
// The tape records whole-matrix operations (a Wengert list of matrix ops, not a graph
// of scalars). Every node owns its value and gradient matrices; clear() only rewinds
// the node counter, so a tape reused across learner steps with repeating shapes keeps
// all its buffers and allocates nothing. Ops are free functions (see ops.hpp) that
// append a node and register a plain function pointer for their backward rule.
#include "ho2/ad/eigen_core.hpp"

#include <deque>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

namespace ho2 {

// Row-major so that a row is one sample and time-major segments (row = t*B + b) are
// contiguous per time step.
template <class T>
using MatrixT = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Matrix = MatrixT<float>;
using MatrixD = MatrixT<double>;

// A trainable tensor: its value and the gradient accumulated by BasicTape::backward.
// `trainable` false freezes it (sequential transfer with fine_tune = false): the
// framework's Adam leaves it unchanged and grad_norm / clip_grad_norm skip it; an
// optimizer with its own update rule must skip it too. Gradients still flow through
// it to the parameters before it.
template <class T>
struct BasicParameter {
  std::string name;
  MatrixT<T> value;
  MatrixT<T> grad;
  bool trainable = true;
};

template <class T>
class BasicTape;

// Handle to a node of a tape; cheap to copy, valid until the tape is cleared.
template <class T>
struct BasicVar {
  BasicTape<T>* tape = nullptr;
  int id = -1;
  int rows() const;  // number of rows of the node's value
  int cols() const;  // number of columns of the node's value
};

template <class T>
using BackwardFn = void (*)(BasicTape<T>& tape, int node);

// One recorded operation, handed by the tape's extension interface to the ops that
// implement it (ops.hpp, the option machinery's fused ops, a plugin's own op). The
// scratch members are op-defined and keep their capacity across BasicTape::clear(),
// which is what makes reuse allocation-free.
template <class T>
struct TapeNode {
  MatrixT<T> value;
  MatrixT<T> grad;
  MatrixT<T> aux;   // op scratch kept for backward (e.g. softmax, normalised input)
  MatrixT<T> aux2;  // second op scratch
  MatrixT<T> aux3;  // backward-only scratch (forward state must survive repeated backward calls)
  std::vector<int> inputs;
  std::vector<int> index;   // op integer data (gather indices, concat offsets, ...)
  std::vector<int> index2;  // second op integer data
  const MatrixT<T>* ext_value = nullptr;  // parameter leaves read the parameter in place
  MatrixT<T>* ext_grad = nullptr;         // ... and accumulate into Parameter::grad
  BackwardFn<T> backward = nullptr;
  T s0 = 0;  // op scalar data
  T s1 = 0;
  int i0 = 0;  // op integer scalars
  int i1 = 0;
  bool requires_grad = false;
  bool grad_pending = false;  // in backward: grad holds nothing yet (it reads as zero)
};

template <class T>
class BasicTape {
 public:
  using Var = BasicVar<T>;

  BasicTape() = default;
  // Vars point at their tape: a tape never moves.
  BasicTape(const BasicTape&) = delete;
  BasicTape& operator=(const BasicTape&) = delete;

  // Leaf holding a copy of value; receives no gradient.
  Var constant(const MatrixT<T>& value);
  // Leaf holding an Eigen expression evaluated straight into the node buffer.
  template <class Derived>
  Var constant_expr(const Eigen::MatrixBase<Derived>& value) {
    TapeNode<T>& n = push_node(nullptr, {});
    n.value = value;
    return last();
  }
  // Leaf reading value in place, no copy (value must stay unchanged and alive while
  // the node is used); receives no gradient. For large inputs shared by many passes.
  Var constant_ref(const MatrixT<T>& value);
  // 1 x 1 constant leaf.
  Var scalar(T value);
  // Leaf reading p.value in place (p must outlive backward); backward adds into p.grad.
  Var param(BasicParameter<T>& p);

  // Value of a node.
  const MatrixT<T>& value(Var v) const { return value(v.id); }
  // Gradient of the last backward() loss with respect to v (throws if v needs no grad).
  const MatrixT<T>& grad(Var v);
  // Whether gradient flows to v (it depends on a parameter and grad mode is on).
  bool requires_grad(Var v) const { return node(v.id).requires_grad; }

  // Back-propagates from a 1 x 1 loss; parameter leaves accumulate into Parameter::grad.
  void backward(Var loss);
  // Forgets all nodes but keeps their buffers for reuse.
  void clear() { size_ = 0; }
  // Off: no-grad mode (actors): nodes record no gradient dependency, backward throws.
  void set_requires_grad(bool on) { requires_grad_ = on; }
  // Current grad mode.
  bool requires_grad() const { return requires_grad_; }
  // Number of nodes recorded since the last clear().
  int size() const { return size_; }

  // ---- extension interface for op implementations (ops.hpp, plugin ops) ----
  // Appends a node depending on inputs; requires_grad is derived from them and the mode.
  TapeNode<T>& push_node(BackwardFn<T> fn, std::initializer_list<int> inputs);
  // Same, with the inputs taken from a list of Vars.
  TapeNode<T>& push_node(BackwardFn<T> fn, std::span<const Var> inputs);
  // Node by id.
  TapeNode<T>& node(int id) { return nodes_[static_cast<std::size_t>(id)]; }
  // Node by id.
  const TapeNode<T>& node(int id) const { return nodes_[static_cast<std::size_t>(id)]; }
  // Value of node id (the parameter itself for parameter leaves).
  const MatrixT<T>& value(int id) const {
    const TapeNode<T>& n = node(id);
    return n.ext_value != nullptr ? *n.ext_value : n.value;
  }
  // Gradient accumulator of node id; backward rules add into it.
  MatrixT<T>& grad_buffer(int id) {
    bool first = false;
    MatrixT<T>& g = grad_buffer(id, first);
    if (first) g.setZero();
    return g;
  }
  // The same for a rule that can write its whole contribution in one pass: `first`
  // says whether the buffer holds nothing yet, and then it has the node's shape but
  // undefined entries, and the rule must assign every entry instead of adding. An
  // intermediate's accumulator is only zeroed when a rule adds into it first, so the
  // common case (one consumer) writes each gradient once.
  MatrixT<T>& grad_buffer(int id, bool& first) {
    TapeNode<T>& n = node(id);
    if (n.ext_grad != nullptr) {
      first = false;
      return *n.ext_grad;
    }
    first = n.grad_pending;
    if (first) {
      n.grad.resize(value(id).rows(), value(id).cols());
      n.grad_pending = false;
    }
    return n.grad;
  }
  // Var of the most recently pushed node.
  Var last() { return Var{this, size_ - 1}; }

 private:
  TapeNode<T>& push_raw(BackwardFn<T> fn);

  std::deque<TapeNode<T>> nodes_;  // deque: references stay valid while pushing
  int size_ = 0;
  bool requires_grad_ = true;
};

template <class T>
int BasicVar<T>::rows() const {
  return static_cast<int>(tape->value(id).rows());
}
template <class T>
int BasicVar<T>::cols() const {
  return static_cast<int>(tape->value(id).cols());
}

using Tape = BasicTape<float>;
using Var = BasicVar<float>;
using Parameter = BasicParameter<float>;
using TapeD = BasicTape<double>;
using VarD = BasicVar<double>;
using ParameterD = BasicParameter<double>;

extern template class BasicTape<float>;
extern template class BasicTape<double>;

}  // namespace ho2
