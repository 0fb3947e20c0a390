#pragma once
// Global gradient-norm clipping over a parameter set.
#include "ho2/ad/parameter_set.hpp"

namespace ho2 {

// L2 norm of the gradients of the trainable parameters taken together.
template <class T> double grad_norm(const BasicParameterSet<T>& params);
// Scales the trainable parameters' gradients by max_norm / norm when norm > max_norm; returns the norm
// before clipping.
template <class T> double clip_grad_norm(BasicParameterSet<T>& params, double max_norm);

}  // namespace ho2
