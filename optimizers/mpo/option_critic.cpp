#include "option_critic.hpp"

#include <stdexcept>

namespace ho2::mpo {

template <class T>
BasicOptionCritic<T>::BasicOptionCritic(BasicParameterSet<T>& params, const CriticShape& shape, Rng& rng)
    : num_options_(shape.num_options),
      torso_(params, "critic.torso", shape.observation_size + shape.action_size + shape.num_options, shape.torso,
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
BasicVar<T> BasicOptionCritic<T>::heads(BasicVar<T> x, std::span<const int> task) const {
  for (std::size_t i = 0; i + 1 < heads_.size(); ++i) x = elu(heads_[i](x, task));
  return heads_.back()(x, task);
}

template <class T>
BasicVar<T> BasicOptionCritic<T>::operator()(BasicVar<T> observation, BasicVar<T> action, std::span<const int> option,
                                             std::span<const int> task) const {
  if (observation.rows() != action.rows()) throw std::invalid_argument("mpo critic: one action per observation needed");
  return heads(torso_(concat_cols({observation, action_inputs(action, option, task)})), task);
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
