#pragma once
// The backward of a node whose value is y = elu(v) and which keeps only y (the fused
// linear_elu and conv2d_elu): elu'(v) is 1 for v > 0 and exp(v) = y + 1 otherwise,
// so the gradient at the pre-activation is g * (min(y, 0) + 1).
#include "ho2/ad/parallel.hpp"
#include "ho2/ad/tape.hpp"

namespace ho2::detail {

template <class T>
void elu_input_gradient(const TapeNode<T>& n, MatrixT<T>& out) {
  out.resize(n.grad.rows(), n.grad.cols());
  parallel_rows(n.grad.rows(), n.grad.cols(), [&](Eigen::Index s, Eigen::Index c) {
    out.middleRows(s, c).array() = n.grad.middleRows(s, c).array() * (n.value.middleRows(s, c).array().min(T(0)) + T(1));
  });
}

}  // namespace ho2::detail
