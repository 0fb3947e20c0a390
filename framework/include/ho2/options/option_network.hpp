#pragma once
// OptionNetwork: the network behind the three policy heads (flat Gaussian, RHPO
// mixture, HO2 options), built from one configuration.
//
//   observation groups --(information asymmetry: each part sees its own groups)-->
//   [camera images of those groups stacked channel-wise -> conv torso (B.2)]
//   torso (Linear + layer norm + tanh, then Linear + activation ...; HO2 paper, Table 3)
//         on the float groups and the conv features side by side
//     -> options:     K Gaussians pi_L(a | s, o), mean and state-dependent scale
//     -> controller:  K logits of pi_C(o | s)        (one head per task if multi-task)
//     -> termination: K logits of beta(s, o)         (one head per task if multi-task)
//
// Parts that see the same groups share one torso (so without information asymmetry
// there is a single torso, as in the gym experiments). Options are shared across
// tasks; controller and terminations get per-task heads selected by each row's task
// index (paper, Table 4, A.3). Option means start spread between the action bounds
// (paper, B.1). The scale is softplus(x) * init_scale / softplus(0) + min_scale, so it
// starts near init_scale and never falls below min_scale.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ho2/ad/conv_torso.hpp"
#include "ho2/ad/modules.hpp"
#include "ho2/ad/parameter_set.hpp"
#include "ho2/env_spec.hpp"
#include "ho2/rng.hpp"

namespace ho2 {

struct OptionNetworkConfig {
  std::vector<int> torso = {256, 256};  // paper, Table 3: policy net 256-256
  std::vector<int> head = {};           // hidden layers of each part after the torso (Table 4: 100)
  ConvTorsoSpec conv;                   // for parts that see camera images (B.2)
  Activation activation = Activation::Elu;
  bool layer_norm_first = true;  // layer norm + tanh on the first torso layer (Table 3)
  int num_options = 4;           // K (Table 3: 4 components)
  bool controller = true;        // pi_C logits (only when K > 1)
  bool terminations = true;      // beta logits (only when K > 1)
  double init_scale = 0.3;
  double min_scale = 1e-4;
  bool spread_option_means = true;
  // Means squashed into the action bounds: mid + half * tanh(x) per dimension. An
  // unbounded mean drifts past the bounds, where the simulator clips and the
  // critic's tanh(a) saturates, so Q no longer tells actions apart there.
  bool tanh_mean = true;
  bool multi_task_heads = false;
  // Observation groups each part sees; empty = every group.
  std::vector<std::string> option_groups, controller_groups, termination_groups;
};

template <class T>
struct OptionNetworkOutput {
  BasicVar<T> mean;                               // N x (K*A)
  BasicVar<T> stddev;                             // N x (K*A), >= min_scale
  std::optional<BasicVar<T>> controller_logits;   // N x K
  std::optional<BasicVar<T>> termination_logits;  // N x K
};

template <class T>
class OptionNetwork {
 public:
  // Registers every parameter in `params` and initialises them from `rng`. Throws
  // std::invalid_argument on an unknown observation group or inconsistent sizes.
  OptionNetwork(BasicParameterSet<T>& params, const OptionNetworkConfig& config, const EnvSpec& env, Rng& rng);

  // Forward pass of N input rows (EnvSpec::input_size: float groups, then images). `task` gives each row's task
  // index for the per-task heads; empty means task 0 for every row.
  OptionNetworkOutput<T> forward(BasicTape<T>& tape, const MatrixT<T>& observation, std::span<const int> task);

  int num_options() const { return k_; }
  int action_size() const { return a_; }
  bool has_controller() const { return controller_.present; }
  bool has_terminations() const { return termination_.present; }
  // Observation columns a part reads (for tests and diagnostics).
  const std::vector<int>& option_columns() const { return torso_columns_[options_torso_]; }
  const std::vector<int>& controller_columns() const { return torso_columns_[controller_.torso]; }
  const std::vector<int>& termination_columns() const { return torso_columns_[termination_.torso]; }

 private:
  // A controller or termination part: hidden head layers and a K-logit output, each
  // either shared (Mlp) or per task (MultiHeadLinear chain).
  struct LogitPart {
    bool present = false;
    int torso = 0;
    std::optional<BasicMlp<T>> shared;
    std::vector<BasicMultiHeadLinear<T>> per_task;
  };

  int add_torso(const std::vector<int>& columns, const StackedImages& images, Rng& rng);
  // Torso i's input: its float columns, then its conv torso's features.
  BasicVar<T> torso_input(BasicTape<T>& tape, const MatrixT<T>& observation, std::size_t i) const;
  void build_logit_part(LogitPart& part, const std::string& name, const std::vector<std::string>& groups, Rng& rng);
  BasicVar<T> logits(const LogitPart& part, std::span<const int> task) const;

  BasicParameterSet<T>& params_;
  OptionNetworkConfig config_;
  const EnvSpec env_;
  int k_ = 1, a_ = 0, heads_ = 1;
  std::vector<std::vector<int>> torso_columns_;
  std::vector<StackedImages> torso_images_;                  // the camera images each torso sees
  std::vector<std::optional<BasicConvTorso<T>>> convs_;      // their conv torso (empty: no images)
  std::vector<std::optional<BasicMlp<T>>> torsos_;  // empty optional: no torso layers
  std::vector<int> torso_width_;
  int options_torso_ = 0;
  // Options: one joint mean and scale layer without head layers, else one head per option.
  std::optional<BasicLinear<T>> mean_, scale_;
  std::vector<BasicMlp<T>> option_heads_;
  // With tanh_mean on a bounded action space: half range and midpoint per mean
  // column (1 x K*A); empty otherwise.
  MatrixT<T> mean_half_, mean_mid_;
  LogitPart controller_, termination_;
  // Per-forward scratch (kept to avoid allocations).
  std::vector<BasicVar<T>> features_;
  std::vector<int> zero_task_;
};

extern template class OptionNetwork<float>;
extern template class OptionNetwork<double>;

}  // namespace ho2
