#include "ho2/ad/modules.hpp"

#include <cmath>
#include <stdexcept>

namespace ho2 {
// Uniform +-1/sqrt(fan_in): keeps pre-activations O(1) for any width.
template <class T>
void init_uniform(MatrixT<T>& m, int fan_in, Rng& rng) {
  const double bound = 1.0 / std::sqrt(static_cast<double>(fan_in));
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<T>((2.0 * rng.uniform() - 1.0) * bound);
}
template void init_uniform(MatrixT<float>&, int, Rng&);
template void init_uniform(MatrixT<double>&, int, Rng&);

template <class T>
BasicVar<T> activate(BasicVar<T> x, Activation a) {
  switch (a) {
    case Activation::Elu: return elu(x);
    case Activation::Relu: return relu(x);
    case Activation::Tanh: return tanh(x);
    case Activation::Identity: break;
  }
  return x;
}

template <class T>
BasicLinear<T>::BasicLinear(BasicParameterSet<T>& params, const std::string& name, int in, int out, Rng& rng)
    : weight_(&params.add(name + ".weight", in, out)), bias_(&params.add(name + ".bias", 1, out)) {
  init_uniform(weight_->value, in, rng);
}

template <class T>
BasicVar<T> BasicLinear<T>::operator()(BasicVar<T> x) const {
  BasicTape<T>& tape = *x.tape;
  return linear(x, tape.param(*weight_), tape.param(*bias_));
}

template <class T>
BasicLayerNorm<T>::BasicLayerNorm(BasicParameterSet<T>& params, const std::string& name, int dim, T eps)
    : gain_(&params.add(name + ".gain", 1, dim)), bias_(&params.add(name + ".bias", 1, dim)), eps_(eps) {
  gain_->value.setOnes();
}

template <class T>
BasicVar<T> BasicLayerNorm<T>::operator()(BasicVar<T> x) const {
  BasicTape<T>& tape = *x.tape;
  return layer_norm(x, tape.param(*gain_), tape.param(*bias_), eps_);
}

template <class T>
BasicVar<T> BasicLayerNorm<T>::with_tanh(BasicVar<T> x) const {
  BasicTape<T>& tape = *x.tape;
  return layer_norm_tanh(x, tape.param(*gain_), tape.param(*bias_), eps_);
}

template <class T>
BasicMlp<T>::BasicMlp(BasicParameterSet<T>& params, const std::string& name, int in, const std::vector<int>& sizes,
                      Rng& rng, MlpOptions options)
    : options_(options), out_(sizes.empty() ? in : sizes.back()) {
  if (sizes.empty()) throw std::invalid_argument("Mlp: at least one layer size needed");
  layers_.reserve(sizes.size());
  int width = in;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    layers_.emplace_back(params, name + "." + std::to_string(i), width, sizes[i], rng);
    width = sizes[i];
  }
  if (options.layer_norm_tanh_first) norm_.emplace(params, name + ".norm", sizes[0]);
}

template <class T>
BasicVar<T> BasicLinear<T>::with_elu(BasicVar<T> x) const {
  BasicTape<T>& tape = *x.tape;
  return linear_elu(x, tape.param(*weight_), tape.param(*bias_));
}

template <class T>
BasicVar<T> BasicMlp<T>::layer_output(std::size_t i, BasicVar<T> x, const BasicVar<T>* share) const {
  BasicTape<T>& tape = *x.tape;
  const BasicLinear<T>& layer = layers_[i];
  BasicVar<T> w = tape.param(layer.weight());
  if (share != nullptr) {
    const int rows = static_cast<int>(layer.weight().value.rows());
    w = slice_rows(w, rows - x.cols(), x.cols());
  }
  const BasicVar<T> b = share != nullptr ? *share : tape.param(layer.bias());
  if (i + 1 == layers_.size() && !options_.activate_final) return linear(x, w, b);
  if (i == 0 && norm_) return norm_->with_tanh(linear(x, w, b));
  if (options_.activation == Activation::Elu) return linear_elu(x, w, b);  // one fused node
  return activate(linear(x, w, b), options_.activation);
}

template <class T>
BasicVar<T> BasicMlp<T>::operator()(BasicVar<T> x) const {
  for (std::size_t i = 0; i < layers_.size(); ++i) x = layer_output(i, x, nullptr);
  return x;
}

template <class T>
BasicVar<T> BasicMlp<T>::leading(BasicVar<T> u) const {
  BasicTape<T>& tape = *u.tape;
  const BasicLinear<T>& first = layers_.front();
  if (u.cols() > first.weight().value.rows()) throw std::invalid_argument("Mlp: leading inputs wider than the input");
  return linear(u, slice_rows(tape.param(first.weight()), 0, u.cols()), tape.param(first.bias()));
}

template <class T>
BasicVar<T> BasicMlp<T>::with_leading(BasicVar<T> v, BasicVar<T> share) const {
  if (v.cols() > layers_.front().weight().value.rows())
    throw std::invalid_argument("Mlp: trailing inputs wider than the input");
  BasicVar<T> x = layer_output(0, v, &share);
  for (std::size_t i = 1; i < layers_.size(); ++i) x = layer_output(i, x, nullptr);
  return x;
}

template <class T>
BasicVar<T> BasicMlp<T>::with_leading(BasicVar<T> v, BasicVar<T> share, const BasicMultiHeadLinear<T>& head,
                                     std::span<const int> task) const {
  const bool fused = layers_.size() >= 2 && options_.activate_final && options_.activation == Activation::Elu &&
                     head.out() == 1;
  if (!fused) return head(with_leading(v, share), task);
  if (v.cols() > layers_.front().weight().value.rows())
    throw std::invalid_argument("Mlp: trailing inputs wider than the input");
  BasicTape<T>& tape = *v.tape;
  BasicVar<T> x = layer_output(0, v, &share);
  for (std::size_t i = 1; i + 1 < layers_.size(); ++i) x = layer_output(i, x, nullptr);
  const BasicLinear<T>& last = layers_.back();
  return linear_elu_head(x, tape.param(last.weight()), tape.param(last.bias()), tape.param(head.weight()),
                         tape.param(head.bias()), task);
}

template <class T>
BasicMultiHeadLinear<T>::BasicMultiHeadLinear(BasicParameterSet<T>& params, const std::string& name, int in, int out,
                                              int heads, Rng& rng)
    : weight_(&params.add(name + ".weight", heads * in, out)), bias_(&params.add(name + ".bias", heads, out)) {
  init_uniform(weight_->value, in, rng);
}

template <class T>
BasicVar<T> BasicMultiHeadLinear<T>::operator()(BasicVar<T> x, std::span<const int> task) const {
  BasicTape<T>& tape = *x.tape;
  return multi_head_linear(x, tape.param(*weight_), tape.param(*bias_), task);
}

template BasicVar<float> activate(BasicVar<float>, Activation);
template BasicVar<double> activate(BasicVar<double>, Activation);
template class BasicLinear<float>;
template class BasicLinear<double>;
template class BasicLayerNorm<float>;
template class BasicLayerNorm<double>;
template class BasicMlp<float>;
template class BasicMlp<double>;
template class BasicMultiHeadLinear<float>;
template class BasicMultiHeadLinear<double>;

}  // namespace ho2
