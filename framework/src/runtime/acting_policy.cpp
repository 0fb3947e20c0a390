#include "ho2/runtime/acting_policy.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "ho2/ad/parameter_set.hpp"
#include "ho2/runtime/experiment.hpp"

namespace ho2 {

ActingPolicy::ActingPolicy(const Experiment& experiment)
    : policy_(experiment.make_policy()), inference_(experiment.make_inference()),
      observation_(1, experiment.env().input_size()) {
  tape_.set_requires_grad(false);  // acting never differentiates
}

void ActingPolicy::copy_parameters(const ParameterSet& source, const ObservationScaling& scaling) {
  policy_->parameters().copy_from(source);
  scaling_ = scaling;
}

ActingPolicy::Choice ActingPolicy::act(ObservationView observation, int task, OptionState& state, Rng& rng,
                                       bool use_mean, std::span<float> action) {
  if (observation.values.size() + observation.pixels.size() != static_cast<std::size_t>(observation_.cols()))
    throw std::invalid_argument("ActingPolicy::act: an observation of " + std::to_string(observation.values.size()) +
                                " values and " + std::to_string(observation.pixels.size()) + " pixels for an input of " +
                                std::to_string(observation_.cols()));
  std::copy(observation.values.begin(), observation.values.end(), observation_.data());
  scaling_.apply(std::span<float>(observation_.data(), observation.values.size()));
  pixels_to_input(observation.pixels, observation_.data() + observation.values.size());
  tape_.clear();
  const int tasks[1] = {task};
  const PolicyOutput out = policy_->forward(tape_, observation_, tasks);
  const int k = out.num_options;
  controller_probs_.assign(static_cast<std::size_t>(k), 1.f);
  if (out.controller_logits) {
    const Matrix& logits = tape_.value(*out.controller_logits);
    const float top = logits.row(0).maxCoeff();
    float total = 0;
    for (int o = 0; o < k; ++o) total += controller_probs_[static_cast<std::size_t>(o)] = std::exp(logits(0, o) - top);
    for (float& p : controller_probs_) p /= total;
  }
  termination_probs_.clear();
  if (out.termination_logits) {
    const Matrix& logits = tape_.value(*out.termination_logits);
    for (int o = 0; o < k; ++o) termination_probs_.push_back(1.f / (1.f + std::exp(-logits(0, o))));
  }
  const int option = inference_->act(state, controller_probs_, termination_probs_, rng);
  const Matrix& mean = tape_.value(out.mean);
  const Matrix& stddev = tape_.value(out.stddev);
  const int a = out.action_size;
  constexpr double kHalfLog2Pi = 0.91893853320467274178;
  double log_prob = 0;
  for (int i = 0; i < a; ++i) {
    const float m = mean(0, option * a + i), s = stddev(0, option * a + i);
    const double z = use_mean ? 0.0 : rng.normal();
    action[static_cast<std::size_t>(i)] = m + s * static_cast<float>(z);
    log_prob -= 0.5 * z * z + std::log(static_cast<double>(s)) + kHalfLog2Pi;
  }
  return {option, static_cast<float>(log_prob)};
}

}  // namespace ho2
