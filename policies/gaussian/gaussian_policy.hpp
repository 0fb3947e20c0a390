#pragma once
// GaussianPolicy: the flat MPO policy, one diagonal Gaussian (K = 1) with state-dependent mean and scale; no
// controller, no terminations (docs/algorithm.md, "MPO update").
#include "ho2/options/network_policy_head.hpp"
#include "ho2/settings.hpp"

namespace ho2 {

class GaussianPolicy final : public NetworkPolicyHead {
 public:
  GaussianPolicy(const Settings& settings, const EnvSpec& env, std::uint64_t seed);
};

}  // namespace ho2
