#pragma once
// OptionPolicy: the HO2 option policy, K Gaussian options pi_L(a | s, o), a controller pi_C(o | s) and a termination
// beta(s, o) per option (docs/algorithm.md, "The option policy").
#include "ho2/options/network_policy_head.hpp"
#include "ho2/settings.hpp"

namespace ho2 {

class OptionPolicy final : public NetworkPolicyHead {
 public:
  OptionPolicy(const Settings& settings, const EnvSpec& env, std::uint64_t seed);
};

}  // namespace ho2
