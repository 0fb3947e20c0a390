#include "ho2/ad/tape.hpp"

#include <stdexcept>

namespace ho2 {

template <class T>
TapeNode<T>& BasicTape<T>::push_raw(BackwardFn<T> fn) {
  if (static_cast<std::size_t>(size_) == nodes_.size()) nodes_.emplace_back();
  TapeNode<T>& n = nodes_[static_cast<std::size_t>(size_++)];
  // Reset the bookkeeping only; matrices and vectors keep their storage.
  n.inputs.clear();
  n.index.clear();
  n.index2.clear();
  n.ext_value = nullptr;
  n.ext_grad = nullptr;
  n.backward = fn;
  n.s0 = n.s1 = T(0);
  n.i0 = n.i1 = 0;
  n.requires_grad = false;
  n.grad_pending = false;
  return n;
}

template <class T>
TapeNode<T>& BasicTape<T>::push_node(BackwardFn<T> fn, std::initializer_list<int> inputs) {
  TapeNode<T>& n = push_raw(fn);
  for (int id : inputs) {
    n.inputs.push_back(id);
    n.requires_grad = n.requires_grad || node(id).requires_grad;
  }
  n.requires_grad = n.requires_grad && requires_grad_;
  return n;
}

template <class T>
TapeNode<T>& BasicTape<T>::push_node(BackwardFn<T> fn, std::span<const Var> inputs) {
  TapeNode<T>& n = push_raw(fn);
  for (const Var& v : inputs) {
    if (v.tape != this) throw std::invalid_argument("ad: Var belongs to another tape");
    n.inputs.push_back(v.id);
    n.requires_grad = n.requires_grad || node(v.id).requires_grad;
  }
  n.requires_grad = n.requires_grad && requires_grad_;
  return n;
}

template <class T>
BasicVar<T> BasicTape<T>::constant(const MatrixT<T>& value) {
  TapeNode<T>& n = push_raw(nullptr);
  n.value = value;
  return last();
}

template <class T>
BasicVar<T> BasicTape<T>::constant_ref(const MatrixT<T>& value) {
  TapeNode<T>& n = push_raw(nullptr);
  n.ext_value = &value;
  return last();
}

template <class T>
BasicVar<T> BasicTape<T>::scalar(T value) {
  TapeNode<T>& n = push_raw(nullptr);
  n.value.resize(1, 1);
  n.value(0, 0) = value;
  return last();
}

template <class T>
BasicVar<T> BasicTape<T>::param(BasicParameter<T>& p) {
  TapeNode<T>& n = push_raw(nullptr);
  n.ext_value = &p.value;
  n.ext_grad = &p.grad;
  n.requires_grad = requires_grad_;
  // Accumulation needs a correctly shaped grad; a fresh parameter gets zeros.
  if (requires_grad_ && (p.grad.rows() != p.value.rows() || p.grad.cols() != p.value.cols()))
    p.grad.setZero(p.value.rows(), p.value.cols());
  return last();
}

template <class T>
const MatrixT<T>& BasicTape<T>::grad(Var v) {
  if (!node(v.id).requires_grad) throw std::logic_error("ad: grad() of a node that does not require grad");
  return grad_buffer(v.id);  // a node no gradient reached reads as zero
}

template <class T>
void BasicTape<T>::backward(Var loss) {
  if (!requires_grad_) throw std::logic_error("ad: backward() in no-grad mode");
  if (loss.tape != this || loss.id < 0 || loss.id >= size_)
    throw std::invalid_argument("ad: backward() of a Var not on this tape");
  const MatrixT<T>& lv = value(loss.id);
  if (lv.rows() != 1 || lv.cols() != 1) throw std::invalid_argument("ad: backward() needs a 1 x 1 loss");
  if (!node(loss.id).requires_grad) return;  // nothing depends on a parameter
  // Every intermediate accumulator starts empty (grad_buffer zeroes it or lets the
  // first rule overwrite it); parameter grads accumulate across backward calls by
  // design. A node that no gradient reached contributes nothing, so its rule is
  // skipped.
  for (int i = 0; i <= loss.id; ++i) {
    TapeNode<T>& n = node(i);
    n.grad_pending = n.requires_grad && n.ext_grad == nullptr;
  }
  grad_buffer(loss.id)(0, 0) += T(1);
  for (int i = loss.id; i >= 0; --i) {
    TapeNode<T>& n = node(i);
    if (n.requires_grad && n.backward != nullptr && !n.grad_pending) n.backward(*this, i);
  }
}

template class BasicTape<float>;
template class BasicTape<double>;

}  // namespace ho2
