#include "option_critic.hpp"

#include <stdexcept>

namespace ho2::mpo {

namespace {

template <class T>
std::optional<BasicConvTorso<T>> make_conv(BasicParameterSet<T>& params, const CriticShape& shape, Rng& rng) {
  if (shape.images.empty()) return std::nullopt;
  return std::optional<BasicConvTorso<T>>(std::in_place, params, "critic.conv", shape.images.height,
                                          shape.images.width, shape.images.channels, shape.conv, rng);
}

}  // namespace

template <class T>
BasicOptionCritic<T>::BasicOptionCritic(BasicParameterSet<T>& params, const CriticShape& shape, Rng& rng)
    : num_options_(shape.num_options), observation_size_(shape.observation_size),
      image_columns_(shape.images.columns), conv_(make_conv(params, shape, rng)),
      torso_(params, "critic.torso",
             shape.observation_size + (conv_ ? conv_->out() : 0) + shape.action_size + shape.num_options, shape.torso,
             rng, MlpOptions{Activation::Elu, true, true}) {
  int width = torso_.out();
  heads_.reserve(shape.head.size() + 1);
  for (std::size_t i = 0; i < shape.head.size(); ++i) {
    heads_.emplace_back(params, "critic.head." + std::to_string(i), width, shape.head[i], shape.num_tasks, rng);
    width = shape.head[i];
  }
  heads_.emplace_back(params, "critic.head.out", width, 1, shape.num_tasks, rng);
}

template <class T>
BasicVar<T> BasicOptionCritic<T>::action_inputs(BasicVar<T> action, std::span<const int> option,
                                                std::span<const int> task) const {
  const auto rows = static_cast<std::size_t>(action.rows());
  if (option.size() != rows || task.size() != rows)
    throw std::invalid_argument("mpo critic: one option and one task per row needed");
  // tanh bounds the action input whatever the policy sampled (HO2 paper, Table 3).
  return concat_cols({tanh(action), one_hot(*action.tape, option, num_options_)});
}

template <class T>
BasicVar<T> BasicOptionCritic<T>::state_input(BasicVar<T> observation) const {
  if (!conv_) return observation;
  // Observations are constants (never differentiated): the images are gathered from
  // the value.
  BasicTape<T>& tape = *observation.tape;
  const BasicVar<T> images =
      (*conv_)(tape.constant_expr(tape.value(observation)(Eigen::all, std::span<const int>(image_columns_))));
  if (observation_size_ == 0) return images;
  return concat_cols({slice_cols(observation, 0, observation_size_), images});
}

template <class T>
BasicVar<T> BasicOptionCritic<T>::heads(BasicVar<T> x, std::span<const int> task) const {
  for (std::size_t i = 0; i + 1 < heads_.size(); ++i) x = elu(heads_[i](x, task));
  return heads_.back()(x, task);
}

template <class T>
BasicVar<T> BasicOptionCritic<T>::operator()(BasicVar<T> observation, BasicVar<T> action, std::span<const int> option,
                                             std::span<const int> task) const {
  if (observation.rows() != action.rows()) throw std::invalid_argument("mpo critic: one action per observation needed");
  return heads(torso_(concat_cols({state_input(observation), action_inputs(action, option, task)})), task);
}

template <class T>
BasicVar<T> BasicOptionCritic<T>::from_state_share(BasicVar<T> share, BasicVar<T> action, std::span<const int> option,
                                                   std::span<const int> task) const {
  if (share.rows() != action.rows()) throw std::invalid_argument("mpo critic: one action per state share needed");
  // Without hidden head layers the torso's last layer and the output go as one node.
  if (heads_.size() == 1) return torso_.with_leading(action_inputs(action, option, task), share, heads_.back(), task);
  return heads(torso_.with_leading(action_inputs(action, option, task), share), task);
}

template class BasicOptionCritic<float>;
template class BasicOptionCritic<double>;

}  // namespace ho2::mpo
