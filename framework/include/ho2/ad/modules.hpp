#pragma once
// Network building blocks. A module registers its parameters in a ParameterSet under
// "<name>.<part>" and keeps references to them; calling it records ops on the tape of
// its input Var. Initial weights are uniform in +-1/sqrt(fan_in), biases zero.
#include "ho2/ad/ops.hpp"
#include "ho2/ad/parameter_set.hpp"
#include "ho2/rng.hpp"

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace ho2 {

enum class Activation { Elu, Relu, Tanh, Identity };

// Fills m uniformly in +-1/sqrt(fan_in) (every module's initial weights).
template <class T> void init_uniform(MatrixT<T>& m, int fan_in, Rng& rng);

// Applies an activation function.
template <class T> BasicVar<T> activate(BasicVar<T> x, Activation a);

// x W + b with W in x out ("<name>.weight") and b 1 x out ("<name>.bias").
template <class T>
class BasicLinear {
 public:
  // Registers and initialises the weight and bias.
  BasicLinear(BasicParameterSet<T>& params, const std::string& name, int in, int out, Rng& rng);
  // Applies the layer to an N x in Var.
  BasicVar<T> operator()(BasicVar<T> x) const;
  // elu of the layer's output, as one fused node (linear_elu).
  BasicVar<T> with_elu(BasicVar<T> x) const;
  // The in x out weight.
  BasicParameter<T>& weight() const { return *weight_; }
  // The 1 x out bias.
  BasicParameter<T>& bias() const { return *bias_; }

 private:
  BasicParameter<T>* weight_;
  BasicParameter<T>* bias_;
};

// Per-row layer norm with learned gain ("<name>.gain", ones) and bias ("<name>.bias").
template <class T>
class BasicLayerNorm {
 public:
  // Registers gain and bias of width dim.
  BasicLayerNorm(BasicParameterSet<T>& params, const std::string& name, int dim, T eps = T(1e-5));
  // Normalises each row of an N x dim Var.
  BasicVar<T> operator()(BasicVar<T> x) const;
  // tanh of the normalised rows, as one node.
  BasicVar<T> with_tanh(BasicVar<T> x) const;

 private:
  BasicParameter<T>* gain_;
  BasicParameter<T>* bias_;
  T eps_;
};

struct MlpOptions {
  Activation activation = Activation::Elu;  // after every hidden layer
  // The paper's torso: the first layer's output goes through layer norm then tanh
  // (instead of the activation).
  bool layer_norm_tanh_first = false;
  bool activate_final = false;  // also activate the last layer (torsos), not for heads
};

template <class T>
class BasicMultiHeadLinear;

// Stack of Linear layers "<name>.<i>" of widths in -> sizes[0] -> ... -> sizes.back().
template <class T>
class BasicMlp {
 public:
  // Registers every layer (and "<name>.norm" when layer_norm_tanh_first).
  BasicMlp(BasicParameterSet<T>& params, const std::string& name, int in, const std::vector<int>& sizes, Rng& rng,
           MlpOptions options = {});
  // Applies the network to an N x in Var.
  BasicVar<T> operator()(BasicVar<T> x) const;
  // The network in two parts for inputs x = [u, v] (u: the first cols(u) inputs) when
  // many rows share one u (the E-step's action samples at one state): leading(u) is
  // u's share of the first layer, u W_u + b, computed once; with_leading(v, share)
  // finishes the rows, row r using share row r (a single share row serves every row):
  // with_leading(v, leading(u)) equals operator()([u, v]) up to rounding, and the
  // shared part is not recomputed per row.
  BasicVar<T> leading(BasicVar<T> u) const;
  BasicVar<T> with_leading(BasicVar<T> v, BasicVar<T> share) const;
  // head(with_leading(v, share), task) for a one-column head (a critic's Q): when the
  // last layer is an elu layer, it and the head are one linear_elu_head node, which
  // without gradients never writes the last hidden layer.
  BasicVar<T> with_leading(BasicVar<T> v, BasicVar<T> share, const BasicMultiHeadLinear<T>& head,
                           std::span<const int> task) const;
  // Output width.
  int out() const { return out_; }

 private:
  // Layer i on x with its activation; for the first layer, `share` (when set) stands
  // in for the bias and x holds the trailing inputs only.
  BasicVar<T> layer_output(std::size_t i, BasicVar<T> x, const BasicVar<T>* share) const;

  std::vector<BasicLinear<T>> layers_;
  std::optional<BasicLayerNorm<T>> norm_;
  MlpOptions options_;
  int out_;
};

// H linear heads sharing one input; row r uses head task[r]. Weight "<name>.weight" is
// (H * in) x out (head h in rows [h*in, (h+1)*in)), bias "<name>.bias" is H x out.
template <class T>
class BasicMultiHeadLinear {
 public:
  // Registers and initialises all heads.
  BasicMultiHeadLinear(BasicParameterSet<T>& params, const std::string& name, int in, int out, int heads, Rng& rng);
  // Applies head task[r] to row r of an N x in Var (task.size() == N).
  BasicVar<T> operator()(BasicVar<T> x, std::span<const int> task) const;
  // Number of heads.
  int heads() const { return static_cast<int>(bias_->value.rows()); }
  // Output width.
  int out() const { return static_cast<int>(bias_->value.cols()); }
  // The (H * in) x out weight.
  BasicParameter<T>& weight() const { return *weight_; }
  // The H x out bias.
  BasicParameter<T>& bias() const { return *bias_; }

 private:
  BasicParameter<T>* weight_;
  BasicParameter<T>* bias_;
};

using Linear = BasicLinear<float>;
using LinearD = BasicLinear<double>;
using LayerNorm = BasicLayerNorm<float>;
using LayerNormD = BasicLayerNorm<double>;
using Mlp = BasicMlp<float>;
using MlpD = BasicMlp<double>;
using MultiHeadLinear = BasicMultiHeadLinear<float>;
using MultiHeadLinearD = BasicMultiHeadLinear<double>;

extern template class BasicLinear<float>;
extern template class BasicLinear<double>;
extern template class BasicLayerNorm<float>;
extern template class BasicLayerNorm<double>;
extern template class BasicMlp<float>;
extern template class BasicMlp<double>;
extern template class BasicMultiHeadLinear<float>;
extern template class BasicMultiHeadLinear<double>;

}  // namespace ho2
