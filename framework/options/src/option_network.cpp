// OptionNetwork (see option_network.hpp).
#include "ho2/options/option_network.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ho2 {
namespace {

// Final layers start small so that the B.1 mean spread and the initial scale are
// what the policy outputs at first, not random torso features.
constexpr double kOutputWeightScale = 1e-2;

// Float observation columns of the named groups (in observation order); empty =
// all. Names may also be image groups (stacked_images reads those).
std::vector<int> group_columns(const EnvSpec& env, const std::vector<std::string>& names, const char* part) {
  for (const std::string& name : names)
    if (env.group(name) == nullptr && env.image(name) == nullptr) {
      std::string known;
      for (const auto& g : env.groups) known += (known.empty() ? "" : ", ") + g.name;
      for (const auto& g : env.images) known += (known.empty() ? "" : ", ") + g.name;
      throw std::invalid_argument(std::string("policy: ") + part + " group '" + name +
                                  "' is not an observation group (groups: " + known + ")");
    }
  std::vector<int> cols;
  for (const ObservationGroup& g : env.groups) {
    if (!names.empty() && std::find(names.begin(), names.end(), g.name) == names.end()) continue;
    for (int c = 0; c < g.size; ++c) cols.push_back(g.offset + c);
  }
  if (env.groups.empty() && names.empty())
    for (int c = 0; c < env.observation_size; ++c) cols.push_back(c);
  return cols;
}

StackedImages part_images(const EnvSpec& env, const std::vector<std::string>& names, const char* part) {
  try {
    return stacked_images(env, names);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("policy: ") + part + " " + e.what());
  }
}

template <class T>
void scale_weight(BasicParameter<T>& w) {
  w.value *= T(kOutputWeightScale);
}

}  // namespace

template <class T>
OptionNetwork<T>::OptionNetwork(BasicParameterSet<T>& params, const OptionNetworkConfig& config, const EnvSpec& env,
                                Rng& rng)
    : params_(params), config_(config), env_(env), k_(config.num_options), a_(env.action_size) {
  if (k_ < 1) throw std::invalid_argument("policy: num_options must be >= 1");
  if (a_ < 1) throw std::invalid_argument("policy: the environment has no actions");
  if (env.input_size() < 1) throw std::invalid_argument("policy: the environment has no observations");
  for (int w : config.torso)
    if (w < 1) throw std::invalid_argument("policy: torso widths must be >= 1");
  for (int w : config.head)
    if (w < 1) throw std::invalid_argument("policy: head widths must be >= 1");
  if (!(config.min_scale > 0.0) || !(config.init_scale > 0.0))
    throw std::invalid_argument("policy: init_scale and min_scale must be > 0");
  const bool bounded = !env.action_low.empty() || !env.action_high.empty();
  if (bounded && (static_cast<int>(env.action_low.size()) != a_ || static_cast<int>(env.action_high.size()) != a_))
    throw std::invalid_argument("policy: action bounds do not match the action size");
  heads_ = config.multi_task_heads ? std::max(1, env.num_tasks()) : 1;

  options_torso_ = add_torso(group_columns(env, config.option_groups, "option"),
                             part_images(env, config.option_groups, "option"), rng);
  const int in = torso_width_[options_torso_];
  // Mean biases: option o starts at the centre of the o-th of K equal slices of
  // [low, high] per action dimension (HO2 paper, B.1); without spreading, at the centre.
  // With squashed means the bias is the pre-tanh value of that point.
  const bool squash = bounded && config.tanh_mean;
  auto mean_bias = [&](int o, int d) {
    const double lo = bounded ? env.action_low[d] : -1.0, hi = bounded ? env.action_high[d] : 1.0;
    const double f = config.spread_option_means ? (o + 0.5) / k_ : 0.5;
    return T(squash ? std::atanh(2.0 * f - 1.0) : lo + f * (hi - lo));
  };
  if (squash) {
    mean_half_.resize(1, k_ * a_);
    mean_mid_.resize(1, k_ * a_);
    for (int o = 0; o < k_; ++o)
      for (int d = 0; d < a_; ++d) {
        mean_half_(0, o * a_ + d) = T(0.5 * (env.action_high[d] - env.action_low[d]));
        mean_mid_(0, o * a_ + d) = T(0.5 * (env.action_high[d] + env.action_low[d]));
      }
  }
  if (config.head.empty()) {
    mean_.emplace(params, "options.mean", in, k_ * a_, rng);
    scale_.emplace(params, "options.scale", in, k_ * a_, rng);
    scale_weight(mean_->weight());
    scale_weight(scale_->weight());
    for (int o = 0; o < k_; ++o)
      for (int d = 0; d < a_; ++d) mean_->bias().value(0, o * a_ + d) = mean_bias(o, d);
  } else {
    std::vector<int> sizes = config.head;
    sizes.push_back(2 * a_);  // [mean | scale] of one option
    MlpOptions opt;
    opt.activation = config.activation;
    for (int o = 0; o < k_; ++o) {
      const std::string name = "options." + std::to_string(o);
      option_heads_.emplace_back(params, name, in, sizes, rng, opt);
      const std::string last = name + "." + std::to_string(sizes.size() - 1);
      scale_weight(params.get(last + ".weight"));
      BasicParameter<T>& bias = params.get(last + ".bias");
      for (int d = 0; d < a_; ++d) bias.value(0, d) = mean_bias(o, d);
    }
  }
  controller_.present = config.controller && k_ > 1;
  termination_.present = config.terminations && k_ > 1;
  if (controller_.present) build_logit_part(controller_, "controller", config.controller_groups, rng);
  if (termination_.present) build_logit_part(termination_, "termination", config.termination_groups, rng);
  features_.resize(torsos_.size());
}

template <class T>
int OptionNetwork<T>::add_torso(const std::vector<int>& columns, const StackedImages& images, Rng& rng) {
  if (columns.empty() && images.empty()) throw std::invalid_argument("policy: a part sees no observation columns");
  for (std::size_t i = 0; i < torso_columns_.size(); ++i)
    if (torso_columns_[i] == columns && torso_images_[i].columns == images.columns) return static_cast<int>(i);
  const int index = static_cast<int>(torsos_.size());
  // Without information asymmetry the single torso is "torso"; further ones are numbered.
  const std::string name = index == 0 ? "torso" : "torso" + std::to_string(index);
  torso_columns_.push_back(columns);
  torso_images_.push_back(images);
  convs_.emplace_back();
  if (!images.empty())
    convs_.back().emplace(params_, name + ".conv", images.height, images.width, images.channels, config_.conv, rng);
  const int in = static_cast<int>(columns.size()) + (convs_.back() ? convs_.back()->out() : 0);
  if (config_.torso.empty()) {
    torsos_.emplace_back();
    torso_width_.push_back(in);
  } else {
    MlpOptions opt;
    opt.activation = config_.activation;
    opt.layer_norm_tanh_first = config_.layer_norm_first;
    opt.activate_final = true;
    torsos_.emplace_back(std::in_place, params_, name, in, config_.torso, rng, opt);
    torso_width_.push_back(config_.torso.back());
  }
  return index;
}

template <class T>
BasicVar<T> OptionNetwork<T>::torso_input(BasicTape<T>& tape, const MatrixT<T>& observation, std::size_t i) const {
  // Spans, not the vectors: an IndexedView holds its indices by value, and copying
  // a vector would allocate on every forward (actors run one row per step).
  const auto columns = [&](const std::vector<int>& cols) {
    if (static_cast<Eigen::Index>(cols.size()) == observation.cols()) return tape.constant(observation);
    return tape.constant_expr(observation(Eigen::all, std::span<const int>(cols)));
  };
  const std::vector<int>& values = torso_columns_[i];
  if (!convs_[i]) return columns(values);
  const BasicVar<T> image_features = (*convs_[i])(columns(torso_images_[i].columns));
  return values.empty() ? image_features : concat_cols({columns(values), image_features});
}

template <class T>
void OptionNetwork<T>::build_logit_part(LogitPart& part, const std::string& name,
                                        const std::vector<std::string>& groups, Rng& rng) {
  part.torso = add_torso(group_columns(env_, groups, name.c_str()), part_images(env_, groups, name.c_str()), rng);
  const int in = torso_width_[part.torso];
  if (heads_ == 1) {
    std::vector<int> sizes = config_.head;
    sizes.push_back(k_);
    MlpOptions opt;
    opt.activation = config_.activation;
    part.shared.emplace(params_, name, in, sizes, rng, opt);
    scale_weight(params_.get(name + "." + std::to_string(sizes.size() - 1) + ".weight"));
    return;
  }
  int width = in;
  for (std::size_t i = 0; i < config_.head.size(); ++i) {
    part.per_task.emplace_back(params_, name + "." + std::to_string(i), width, config_.head[i], heads_, rng);
    width = config_.head[i];
  }
  part.per_task.emplace_back(params_, name + "." + std::to_string(config_.head.size()), width, k_, heads_, rng);
  scale_weight(params_.get(name + "." + std::to_string(config_.head.size()) + ".weight"));
}

template <class T>
BasicVar<T> OptionNetwork<T>::logits(const LogitPart& part, std::span<const int> task) const {
  BasicVar<T> x = features_[static_cast<std::size_t>(part.torso)];
  if (part.shared) return (*part.shared)(x);
  for (std::size_t i = 0; i < part.per_task.size(); ++i) {
    x = part.per_task[i](x, task);
    if (i + 1 < part.per_task.size()) x = activate(x, config_.activation);
  }
  return x;
}

template <class T>
OptionNetworkOutput<T> OptionNetwork<T>::forward(BasicTape<T>& tape, const MatrixT<T>& observation,
                                                 std::span<const int> task) {
  const Eigen::Index n = observation.rows();
  if (observation.cols() != env_.input_size())
    throw std::invalid_argument("policy: observation has " + std::to_string(observation.cols()) +
                                " columns, the environment " + std::to_string(env_.input_size()));
  if (!task.empty() && static_cast<Eigen::Index>(task.size()) != n)
    throw std::invalid_argument("policy: " + std::to_string(task.size()) + " task indices for " + std::to_string(n) +
                                " rows");
  for (int t : task)
    if (t < 0 || t >= std::max(1, env_.num_tasks()))
      throw std::invalid_argument("policy: task index " + std::to_string(t) + " out of range");
  if (task.empty()) {
    zero_task_.assign(static_cast<std::size_t>(n), 0);
    task = zero_task_;
  }
  for (std::size_t i = 0; i < torsos_.size(); ++i) {
    const BasicVar<T> in = torso_input(tape, observation, i);
    features_[i] = torsos_[i] ? (*torsos_[i])(in) : in;
  }
  OptionNetworkOutput<T> out;
  const BasicVar<T> x = features_[static_cast<std::size_t>(options_torso_)];
  BasicVar<T> scale_pre;
  if (mean_) {
    out.mean = (*mean_)(x);
    scale_pre = (*scale_)(x);
  } else {
    std::vector<BasicVar<T>> means, scales;
    for (const BasicMlp<T>& head : option_heads_) {
      const BasicVar<T> y = head(x);
      means.push_back(slice_cols(y, 0, a_));
      scales.push_back(slice_cols(y, a_, a_));
    }
    out.mean = concat_cols(means);
    scale_pre = concat_cols(scales);
  }
  if (mean_half_.size() > 0) out.mean = tanh(out.mean) * tape.constant(mean_half_) + tape.constant(mean_mid_);
  // softplus(0) = log 2: the scale starts at init_scale (+ the floor).
  out.stddev = affine(softplus(scale_pre), T(config_.init_scale / std::log(2.0)), T(config_.min_scale));
  if (controller_.present) out.controller_logits = logits(controller_, task);
  if (termination_.present) out.termination_logits = logits(termination_, task);
  return out;
}

template class OptionNetwork<float>;
template class OptionNetwork<double>;

}  // namespace ho2
