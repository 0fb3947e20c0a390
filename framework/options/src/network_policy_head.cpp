// NetworkPolicyHead (see network_policy_head.hpp).
#include "ho2/options/network_policy_head.hpp"

namespace ho2 {

NetworkPolicyHead::NetworkPolicyHead(const OptionNetworkConfig& config, const EnvSpec& env, std::uint64_t seed)
    : init_rng_(seed), network_(params_, config, env, init_rng_) {}

PolicyOutput NetworkPolicyHead::forward(Tape& tape, const Matrix& observation, std::span<const int> task) {
  OptionNetworkOutput<float> o = network_.forward(tape, observation, task);
  PolicyOutput p;
  p.num_options = network_.num_options();
  p.action_size = network_.action_size();
  p.mean = o.mean;
  p.stddev = o.stddev;
  p.controller_logits = o.controller_logits;
  p.termination_logits = o.termination_logits;
  return p;
}

}  // namespace ho2
