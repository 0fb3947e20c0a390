#pragma once
// NetworkPolicyHead: a PolicyHead that owns its parameters and an OptionNetwork. The
// gaussian, mixture and options plugins are this class with different parts
// switched on (K = 1 / controller / controller + terminations).
#include <cstdint>

#include "ho2/ad/parameter_set.hpp"
#include "ho2/options/option_network.hpp"
#include "ho2/policy_head.hpp"

namespace ho2 {

class NetworkPolicyHead : public PolicyHead {
 public:
  // Parameters are initialised from Rng(seed): equal seeds give equal networks.
  NetworkPolicyHead(const OptionNetworkConfig& config, const EnvSpec& env, std::uint64_t seed);

  PolicyOutput forward(Tape& tape, const Matrix& observation, std::span<const int> task) override;
  ParameterSet& parameters() override { return params_; }
  int num_options() const override { return network_.num_options(); }

  const OptionNetwork<float>& network() const { return network_; }

 private:
  ParameterSet params_;
  Rng init_rng_;
  OptionNetwork<float> network_;
};

}  // namespace ho2
